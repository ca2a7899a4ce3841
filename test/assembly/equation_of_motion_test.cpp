// The equation of motion: its residual against the assembly's pieces, its tangent (with the
// constraint Hessian of a nonlinear constraint) against finite differences of the residual,
// SetTangent against AddTangent, Phi_q evaluated once per state, and the reference scales.
#include "engine/assembly/equation_of_motion.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "constraints/clamp.hpp"
#include "engine/assembly/scales.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

// Central-difference step on coordinates of order 1 [m or -] and the relative tolerance of the
// quotient on the scale of the largest entry (truncation h^2, round-off eps/h).
constexpr double kFdStep = 1e-6;
constexpr double kFdRelTolerance = 1e-6;
// Relative bound of round-off in sums of a few products of O(1) terms [-].
constexpr double kRelRoundoff = 1e-12;

// A nonlinear test constraint: the node's position at distance l from the origin, written as a
// length, Phi = (r.r - l^2) / (2 l); Phi_q = r^T / l; Hessian I / l. It counts its Jacobian
// evaluations.
class Distance final : public Constraint {
 public:
  Distance(int node, double l)
      : Constraint("distance", "test distance", 1, {NodeDof(node, 0), NodeDof(node, 1), NodeDof(node, 2)}, {node}),
        l_(l) {}
  bool is_linear() const override { return false; }
  void CalcPhi(const ConstVecRef& x, const Instant&, VecRef phi) const override {
    phi(0) = (x.squaredNorm() - l_ * l_) / (2.0 * l_);
  }
  void CalcJacobian(const ConstVecRef& x, const Instant&, MatRef G) const override {
    ++jacobian_calls;
    G.row(0) = x.transpose() / l_;
  }
  void CalcGamma(const ConstVecRef&, const ConstVecRef& v, const Instant&, VecRef gamma) const override {
    gamma(0) = -v.squaredNorm() / l_;
  }
  void AddHessian(const ConstVecRef&, const Instant&, const ConstVecRef& lambda, double w, MatRef H) const override {
    H += (w * lambda(0) / l_) * Eigen::MatrixXd::Identity(3, 3);
  }
  mutable int jacobian_calls = 0;

 private:
  double l_;
};

// A damped bent beam with gravity, a force, a follower moment, a clamp and the distance
// constraint at its tip.
struct Fixture {
  Model model;
  Distance* distance = nullptr;
  Fixture() {
    TaperedBeamSpec spec;
    spec.elements = 3;
    spec.material.damping = 1e-3;
    model.AddTaperedBeam(spec);
    model.AddGravity({Vec3(0.0, -9.81, 0.0), {}});
    model.AddNodalForce({2, Vec3(1.0, 2.0, -3.0), {}});
    model.AddNodalMoment({3, Vec3(5.0, -2.0, 10.0), {}});
    model.AddConstraint(MakeClamp(0, model.node_reference(0)));
    auto d = std::make_unique<Distance>(3, 1.0);
    distance = d.get();
    model.AddConstraint(std::move(d));
  }
};

Eigen::MatrixXd Dense(const CscPattern& p, std::span<const double> values) { return Eigen::MatrixXd(View(p, values)); }

// A state near the reference: q, v, a, lambda with reproducible random entries.
struct State {
  Eigen::VectorXd q, v, a, lambda;
};
State RandomState(const Assembly& assembly, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  State s{assembly.model().reference(), Eigen::VectorXd(assembly.num_q()), Eigen::VectorXd(assembly.num_q()),
          Eigen::VectorXd(assembly.num_lambda())};
  for (int i = 0; i < assembly.num_q(); ++i) {
    s.q(i) += u(rng);
    s.v(i) = 20 * u(rng);
    s.a(i) = 500 * u(rng);
  }
  for (int i = 0; i < assembly.num_lambda(); ++i) s.lambda(i) = 1e3 * u(rng);
  return s;
}

TEST(EquationOfMotion, ResidualIsInertiaMinusForcesPlusConstraintForces) {
  const Fixture f;
  const Assembly assembly(f.model);
  EquationOfMotion eom(assembly);
  const State s = RandomState(assembly, 1);
  const Instant at{0.3, 1.0};
  ASSERT_TRUE(eom.Evaluate(at, s.q, s.v));
  const int n = assembly.num_q();
  Eigen::VectorXd Q(n), Ma(n), f_h = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  ASSERT_TRUE(assembly.CalcForces(at, s.q, s.v, Q));
  assembly.MultiplyMass(s.a, Ma);
  std::vector<double> g(static_cast<std::size_t>(assembly.g_pattern().nnz()));
  assembly.CalcConstraintJacobian(at, s.q, g);
  const Eigen::VectorXd constraint_forces = Dense(assembly.g_pattern(), g).transpose() * s.lambda;
  Eigen::VectorXd r(n);
  eom.CalcResidual(0.7, s.a, s.lambda, r, -0.2, &f_h);
  const Eigen::VectorXd expected = 0.7 * Ma - Q - 0.2 * f_h + constraint_forces;
  EXPECT_LT((r - expected).cwiseAbs().maxCoeff(), kRelRoundoff * expected.cwiseAbs().maxCoeff());
  // The force residual, and statics' residual (wM = 0) are the same f = -Q + G^T lambda.
  Eigen::VectorXd f_r(n), r0(n);
  eom.CalcForceResidual(s.lambda, f_r);
  eom.CalcResidual(0.0, s.a, s.lambda, r0);
  EXPECT_LT((f_r - (constraint_forces - Q)).cwiseAbs().maxCoeff(), kRelRoundoff * Q.cwiseAbs().maxCoeff());
  EXPECT_EQ(f_r, r0);
}

TEST(EquationOfMotion, TangentMatchesFiniteDifferencesOfTheResidual) {
  const Fixture f;
  const Assembly assembly(f.model);
  EquationOfMotion eom(assembly);
  const State s = RandomState(assembly, 2);
  const Instant at{0.3, 1.0};
  const int n = assembly.num_q();
  constexpr double wK = 2.0, wC = 3.0, wM = 5.0;
  std::vector<double> h(static_cast<std::size_t>(assembly.qq_pattern().nnz()), 0.0);
  ASSERT_TRUE(eom.AddTangent(at, s.q, s.v, s.lambda, wK, wC, wM, h));
  // wK dR/dq + wC dR/dv + wM dR/da by central differences of R = M a - Q + G^T lambda.
  const auto residual = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a) {
    EquationOfMotion e(assembly);
    e.Evaluate(at, q, v);
    Eigen::VectorXd r(n);
    e.CalcResidual(1.0, a, s.lambda, r);
    return r;
  };
  Eigen::MatrixXd fd(n, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd qp = s.q, qm = s.q, vp = s.v, vm = s.v, ap = s.a, am = s.a;
    qp(j) += kFdStep;
    qm(j) -= kFdStep;
    vp(j) += kFdStep;
    vm(j) -= kFdStep;
    ap(j) += kFdStep;
    am(j) -= kFdStep;
    fd.col(j) = (wK * (residual(qp, s.v, s.a) - residual(qm, s.v, s.a)) +
                 wC * (residual(s.q, vp, s.a) - residual(s.q, vm, s.a)) +
                 wM * (residual(s.q, s.v, ap) - residual(s.q, s.v, am))) /
                (2 * kFdStep);
  }
  const Eigen::MatrixXd H = Dense(assembly.qq_pattern(), h);
  EXPECT_LT((fd - H).cwiseAbs().maxCoeff(), kFdRelTolerance * H.cwiseAbs().maxCoeff());
  // The constraint Hessian is in it: wK lambda / l on the tip position's diagonal.
  std::vector<double> without(h.size(), 0.0);
  assembly.AddTangent(at, s.q, s.v, wK, wC, wM, without);
  const int tip = NodeDof(3, 0);
  const double lambda_d = s.lambda(assembly.constraint_offset(1));
  EXPECT_NEAR(H(tip, tip) - Dense(assembly.qq_pattern(), without)(tip, tip), wK * lambda_d,
              kRelRoundoff * H.cwiseAbs().maxCoeff());
}

TEST(EquationOfMotion, SetTangentAssignsEveryEntry) {
  const Fixture f;
  const Assembly assembly(f.model);
  const EquationOfMotion eom(assembly);
  const State s = RandomState(assembly, 3);
  std::vector<double> added(static_cast<std::size_t>(assembly.qq_pattern().nnz()), 0.0);
  // Stale values (NaN) that SetTangent must overwrite; with wK != 0 the same sums, bitwise.
  std::vector<double> set(added.size(), std::numeric_limits<double>::quiet_NaN());
  ASSERT_TRUE(eom.AddTangent({}, s.q, s.v, s.lambda, 1.0, 0.5, 2.0, added));
  ASSERT_TRUE(eom.SetTangent({}, s.q, s.v, s.lambda, 1.0, 0.5, 2.0, set));
  EXPECT_TRUE(set == added);
}

TEST(EquationOfMotion, EvaluatesPhiQOncePerState) {
  const Fixture f;
  const Assembly assembly(f.model);
  EquationOfMotion eom(assembly);
  const State s = RandomState(assembly, 4);
  ASSERT_TRUE(eom.Evaluate({0.1, 1.0}, s.q, s.v));
  EXPECT_EQ(f.distance->jacobian_calls, 1);
  // The Jacobian of the same state reuses G; a new time, load factor or configuration does not.
  eom.EvaluateConstraintJacobian({0.1, 1.0}, s.q);
  EXPECT_EQ(f.distance->jacobian_calls, 1);
  eom.EvaluateConstraintJacobian({0.2, 1.0}, s.q);
  EXPECT_EQ(f.distance->jacobian_calls, 2);
  eom.EvaluateConstraintJacobian({0.2, 0.5}, s.q);
  EXPECT_EQ(f.distance->jacobian_calls, 3);
  Eigen::VectorXd moved = s.q;
  moved(NodeDof(3, 1)) += 1e-9;
  eom.EvaluateConstraintJacobian({0.2, 0.5}, moved);
  EXPECT_EQ(f.distance->jacobian_calls, 4);
  // And G is that of the configuration asked for.
  std::vector<double> g(static_cast<std::size_t>(assembly.g_pattern().nnz()));
  assembly.CalcConstraintJacobian({}, moved, g);
  EXPECT_EQ(std::vector<double>(eom.constraint_jacobian().begin(), eom.constraint_jacobian().end()), g);
}

TEST(ReferenceScales, LengthVelocityForceAndStiffnessOfTheModel) {
  Model model;
  TaperedBeamSpec spec;  // 1 m, 10 mm -> 30 mm square, steel
  spec.elements = 4;
  model.AddTaperedBeam(spec);
  TaperedBeamSpec shorter = spec;
  shorter.name = "short";
  shorter.length = 0.4;
  shorter.start = Vec3(0.0, 1.0, 0.0);
  model.AddTaperedBeam(shorter);
  {
    const Assembly assembly(model);
    const ReferenceScales s = Scales(assembly);
    EXPECT_EQ(s.length, 1.0);    // the longest body
    EXPECT_EQ(s.velocity, 1.0);  // L / (1 s) without gravity
    EXPECT_EQ(s.force, 1.0);     // 1 N without loads
    EXPECT_NEAR(s.axial_stiffness, spec.material.E * 0.03 * 0.03, kRelRoundoff * spec.material.E * 9e-4);
  }
  // Gravity: V = sqrt(|g| L), F = the weight m |g| of the net gravity.
  model.AddGravity({Vec3(0.0, -6.0, 0.0), {}});
  model.AddGravity({Vec3(0.0, -2.0, 0.0), TimeFunction::Ramp(0.0, 1.0)});
  {
    const Assembly assembly(model);
    const ReferenceScales s = Scales(assembly);
    EXPECT_NEAR(s.velocity, std::sqrt(8.0), kRelRoundoff);
    EXPECT_NEAR(s.force, model.mass() * 8.0, kRelRoundoff * model.mass() * 8.0);
  }
  // A nodal force above the weight sets F.
  model.AddNodalForce({2, Vec3(0.0, 0.0, -1e4), {}});
  const Assembly assembly(model);
  EXPECT_NEAR(Scales(assembly).force, 1e4, kRelRoundoff * 1e4);
}

}  // namespace
}  // namespace ancf
