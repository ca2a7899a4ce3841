// Distributed forces along beams: a cantilever under a uniform load, over the whole length and
// over a part that starts inside an element, against Euler-Bernoulli; a follower load equals the
// dead one at small deflection, and its load stiffness matches finite differences of the forces.
#include <cmath>

#include <gtest/gtest.h>

#include "constraints/clamp.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/model/kinematics.hpp"
#include "engine/model/model.hpp"
#include "engine/statics/statics.hpp"

namespace ancf {
namespace {

constexpr double kLength = 1.0, kSide = 0.01, kE = 2.1e11;

// A uniform steel cantilever along x (nu = 0), clamped at the origin.
Model Cantilever(int elements) {
  Model model;
  TaperedBeamSpec beam;
  beam.length = kLength;
  beam.elements = elements;
  beam.section = {kSide, kSide, kSide, kSide};
  beam.material = {kE, 0.0, 7850.0, 0.0};
  beam.formulation = Formulation::kEnhanced;
  model.AddTaperedBeam(beam);
  const int root = model.bodies().front().nodes.front();
  model.AddConstraint(MakeClamp(root, model.node_reference(root)));
  return model;
}

// Tip deflection of a cantilever under w [N/m] on [a, L]: w (3 L^4 - 4 a^3 L + a^4) / (24 E I).
double TipDeflection(double w, double a) {
  const double I = std::pow(kSide, 4) / 12.0, L = kLength;
  return w * (3.0 * std::pow(L, 4) - 4.0 * a * a * a * L + std::pow(a, 4)) / (24.0 * kE * I);
}

double SolvedTip(Model& model) {
  const Assembly assembly(model);
  const StaticResult r = SolveStatics(assembly);
  EXPECT_TRUE(r.report.ok()) << r.report.message;
  const int tip = model.bodies().front().nodes.back();
  return NodePosition(r.q, tip).z() - NodePosition(model.reference(), tip).z();
}

// The load makes the tip deflect 1e-4 L (geometric nonlinearity of that order, shifting the
// tip's z by less than 1e-8 relative). The mesh's error against Euler-Bernoulli: -1.2e-3 at 16
// elements, -2.5e-4 at 32, -1.7e-6 at 64 (measured), so 64 elements.
constexpr double kTolerance = 1e-5;

TEST(DistributedForce, UniformLoadOnACantileverFollowsEulerBernoulli) {
  const double w = 1e-4 * kLength / TipDeflection(1.0, 0.0);
  for (const double a : {0.0, 0.3}) {  // 0.3 m starts inside the fifth element
    Model model = Cantilever(64);
    model.AddDistributedForce({0, Vec3(0.0, 0.0, w), false, a, -1.0, {}});
    const double expected = TipDeflection(w, a);
    EXPECT_NEAR(SolvedTip(model), expected, kTolerance * expected) << a;
  }
}

TEST(DistributedForce, FollowerLoadEqualsTheDeadOneAtSmallDeflection) {
  // The follower force along the section's z gradient: w r_z, with r_z = e_z in the reference.
  // At 1e-4 rad of rotation they differ in the second order (1e-8).
  const double w = 1e-4 * kLength / TipDeflection(1.0, 0.0);
  Model follower = Cantilever(16), dead = Cantilever(16);
  follower.AddDistributedForce({0, Vec3(0.0, 0.0, w), true, 0.0, -1.0, {}});
  dead.AddDistributedForce({0, Vec3(0.0, 0.0, w), false, 0.0, -1.0, {}});
  const double expected = SolvedTip(dead);
  EXPECT_NEAR(SolvedTip(follower), expected, 1e-6 * expected);
}

TEST(DistributedForce, FollowerLoadStiffnessMatchesFiniteDifferences) {
  // -dQ/dq of the load alone (a model without elements' stiffness in the comparison: the
  // difference of two assemblies, with and without the load).
  Model loaded = Cantilever(3), bare = Cantilever(3);
  loaded.AddDistributedForce({0, Vec3(20.0, -30.0, 50.0), true, 0.2, 0.8, TimeFunction::Ramp(0.0, 2.0)});
  const Assembly a(loaded), b(bare);
  const Instant at{1.0, 0.7};
  Eigen::VectorXd q = loaded.reference();
  for (Eigen::Index i = 0; i < q.size(); ++i) q(i) += 1e-2 * std::sin(1.3 * static_cast<double>(i));
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(q.size());
  const auto load_force = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd Qa(x.size()), Qb(x.size());
    EXPECT_TRUE(a.CalcExternalForces(at, x, Qa));
    EXPECT_TRUE(b.CalcExternalForces(at, x, Qb));
    return Eigen::VectorXd(Qa - Qb);
  };
  std::vector<double> ka(static_cast<std::size_t>(a.qq_pattern().nnz()), 0.0);
  std::vector<double> kb(static_cast<std::size_t>(b.qq_pattern().nnz()), 0.0);
  ASSERT_TRUE(a.AddTangent(at, q, v, 1.0, 0.0, 0.0, ka));
  ASSERT_TRUE(b.AddTangent(at, q, v, 1.0, 0.0, 0.0, kb));
  const Eigen::MatrixXd K =
      Eigen::MatrixXd(SparseMatrix(View(a.qq_pattern(), ka))) - Eigen::MatrixXd(SparseMatrix(View(b.qq_pattern(), kb)));
  constexpr double h = 1e-6;
  Eigen::MatrixXd fd(q.size(), q.size());
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp(j) += h;
    qm(j) -= h;
    fd.col(j) = -(load_force(qp) - load_force(qm)) / (2.0 * h);
  }
  EXPECT_GT(K.cwiseAbs().maxCoeff(), 1.0);
  // The load is linear in q: central differences are exact to round-off of the forces.
  EXPECT_LE((K - fd).cwiseAbs().maxCoeff(), 1e-7 * K.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace ancf
