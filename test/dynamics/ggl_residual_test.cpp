// The GGL residual: zero at consistent initial values, and its analytic Jacobian
// dF/dy + cj dF/dy' against central finite differences.
#include "engine/dynamics/ggl_residual.hpp"

#include <limits>
#include <memory>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "test/constraints/constraint_checks.hpp"

#include "constraints/all.hpp"
#include "engine/dynamics/initial_conditions.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

// Central-difference step (coordinates of order one) and relative tolerance on the entries of the
// order of the largest one.
constexpr double kFdStep = 1e-6;
constexpr double kFdRelTolerance = 1e-6;

// damping: the Kelvin-Voigt coefficient [s]; undamped elements add nothing to the velocity
// columns and are skipped there (BeamElement::HasTangent).
Model PendulumWithJoints(double damping = 1e-3) {
  Model model;
  TaperedBeamSpec beam;
  beam.elements = 3;
  beam.material.damping = damping;
  model.AddTaperedBeam(beam);
  model.AddConstraint(MakeSphericalToGround(0, Vec3::Zero()));
  model.AddConstraint(MakePrescribedMotion(3, 2, 0.0, 0.01, TimeFunction::Ramp(0.0, 1.0)));
  model.AddGravity({Vec3(0.0, -9.81, 0.0), {}});
  model.AddNodalMoment({3, Vec3(0.0, 0.0, 5.0), {}});
  return model;
}

// Two beams joined by a revolute joint that a time function drives (a bilinear constraint whose
// Phi_t depends on q), the second beam held at a distance from a ground point.
Model DrivenLinkage() {
  Model model;
  TaperedBeamSpec first, second;
  first.name = "first";
  first.elements = 2;
  second.name = "second";
  second.elements = 2;
  second.start = Vec3(1.0, 0.0, 0.0);
  second.axis = Vec3(0.0, 1.0, 0.0);
  second.y_axis = Vec3(-1.0, 0.0, 0.0);
  model.AddTaperedBeam(first);
  model.AddTaperedBeam(second);
  const auto side = [&](int node) { return test::Side(model.reference(), node); };
  model.AddConstraint(MakeClamp(0, model.node_reference(0)));
  JointSpec drive;
  drive.type = JointType::kRevolute;
  drive.node = side(3);
  drive.to = side(2);
  drive.point = Vec3(1.0, 0.0, 0.0);
  drive.axis = Vec3(0.0, 0.0, 1.0);
  drive.driven = true;
  drive.drive = TimeFunction::Harmonic(0.3, 2.0, 0.0, 0.0);
  model.AddConstraint(MakeJoint(drive));
  JointSpec distance;
  distance.type = JointType::kDistance;
  distance.node = side(5);
  distance.point = Vec3(2.0, 1.0, 0.0);
  model.AddConstraint(MakeJoint(distance));
  model.AddGravity({Vec3(0.0, -9.81, 0.0), {}});
  return model;
}

// A rigid bar hanging from a revolute joint at its end (offset from its centre of mass), with a
// second rigid body fixed to it by a universal joint: rigidity (bilinear) and joints on rigid
// sides.
Model RigidChain() {
  Model model;
  RigidBodySpec bar;
  bar.name = "bar";
  bar.mass = 2.0;
  bar.inertia = Vec3(0.01, 0.2, 0.2).asDiagonal();
  bar.position = Vec3(0.5, 0.0, 0.0);
  bar.x_axis = Vec3(1.0, 0.2, 0.0);
  const int first = model.rigid_bodies()[static_cast<std::size_t>(model.AddRigidBody(bar))].node;
  RigidBodySpec bob = bar;
  bob.name = "bob";
  bob.position = Vec3(1.5, 0.0, 0.0);
  const int second = model.rigid_bodies()[static_cast<std::size_t>(model.AddRigidBody(bob))].node;
  const auto side = [&](int node) { return test::Side(model.reference(), node); };
  JointSpec pivot;
  pivot.type = JointType::kRevolute;
  pivot.node = side(first);
  pivot.point = Vec3::Zero();
  pivot.axis = Vec3(0.0, 0.1, 1.0);
  model.AddConstraint(MakeJoint(pivot));
  JointSpec cardan;
  cardan.type = JointType::kUniversal;
  cardan.node = side(second);
  cardan.to = side(first);
  cardan.point = Vec3(1.0, 0.0, 0.0);
  cardan.axis = Vec3::UnitZ();
  cardan.axis2 = Vec3::UnitY();
  model.AddConstraint(MakeJoint(cardan));
  model.AddGravity({Vec3(0.0, -9.81, 0.0), {}});
  return model;
}

TEST(GglResidual, VanishesAtConsistentInitialValues) {
  const Model model = PendulumWithJoints();
  const Assembly assembly(model);
  GglSystem ggl(assembly);
  const int n = ggl.num_q(), m = ggl.num_lambda();
  Eigen::VectorXd v0 = Eigen::VectorXd::Zero(n);
  v0(13) = 0.3;  // inconsistent guesses are projected (the prescribed motion moved by t = 0.4 s: assemble)
  InitialConditionSettings settings;
  settings.assemble = true;
  const State s = ConsistentState(assembly, 0.4, model.reference(), v0, settings);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(ggl.size()), yp = y, r(ggl.size());
  y << s.q, s.v, s.lambda, Eigen::VectorXd::Zero(m);
  yp.head(2 * n) << s.v, s.a;
  ASSERT_TRUE(ggl.Residual(0.4, y, yp, r));
  // Force rows scale with the largest force entry (m g, moments); constraint rows are lengths.
  EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, s.lambda.cwiseAbs().maxCoeff())) << r.transpose();
}

TEST(GglResidual, JacobianMatchesFiniteDifferences) {
  // A damped and an undamped pendulum, the driven linkage, and the chain of rigid bodies.
  for (int variant = 0; variant < 4; ++variant) {
    SCOPED_TRACE(variant);
    const Model model = variant < 2    ? PendulumWithJoints(variant == 0 ? 1e-3 : 0.0)
                        : variant == 2 ? DrivenLinkage()
                                       : RigidChain();
    const Assembly assembly(model);
    GglSystem ggl(assembly);
    const int N = ggl.size();
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-0.02, 0.02);
    Eigen::VectorXd y(N), yp(N);
    for (int i = 0; i < N; ++i) {
      y(i) = u(rng);
      yp(i) = 50 * u(rng);
    }
    y.head(ggl.num_q()) += model.reference();
    const double t = 0.5, cj = 1234.5;
    // Stale values (NaN) must all be overwritten: every block is assigned, nothing zeroed.
    std::vector<double> values(static_cast<std::size_t>(ggl.pattern().nnz()), std::numeric_limits<double>::quiet_NaN());
    ASSERT_TRUE(ggl.Jacobian(t, cj, y, values));
    const Eigen::MatrixXd J(View(ggl.pattern(), values));
    ASSERT_TRUE(J.allFinite());  // the comparisons below take maxCoeff, which skips NaN
    Eigen::MatrixXd J_fd(N, N);
    Eigen::VectorXd rp(N), rm(N);
    for (int j = 0; j < N; ++j) {
      // dF/dy_j + cj dF/dy'_j.
      Eigen::VectorXd y_p = y, y_m = y, yp_p = yp, yp_m = yp;
      y_p(j) += kFdStep;
      y_m(j) -= kFdStep;
      ggl.Residual(t, y_p, yp, rp);
      ggl.Residual(t, y_m, yp, rm);
      J_fd.col(j) = (rp - rm) / (2 * kFdStep);
      yp_p(j) += kFdStep;
      yp_m(j) -= kFdStep;
      ggl.Residual(t, y, yp_p, rp);
      ggl.Residual(t, y, yp_m, rm);
      J_fd.col(j) += cj * (rp - rm) / (2 * kFdStep);
    }
    EXPECT_LT((J_fd - J).cwiseAbs().maxCoeff(), kFdRelTolerance * J.cwiseAbs().maxCoeff());
    // Block by block ([F_q, F_v, F_lam, F_mu] x [q, v, lambda, mu]), each on the scale of its own
    // largest entry, so that the O(1) blocks (-I, G^T mu, G, (G v)_q) are checked as closely as
    // the stiff K and cj M ones. The absolute floor of a row block is the round-off of its
    // difference quotients, kRoundoffFactor eps |F_rows| (1 + cj) / h.
    constexpr double kRoundoffFactor = 100.0;
    Eigen::VectorXd r0(N);
    ggl.Residual(t, y, yp, r0);
    const int n = ggl.num_q(), m = ggl.num_lambda();
    const int start[] = {0, n, 2 * n, 2 * n + m, N};
    for (int bi = 0; bi < 4; ++bi) {
      const int rows = start[bi + 1] - start[bi];
      if (rows == 0) continue;
      const double floor = kRoundoffFactor * std::numeric_limits<double>::epsilon() *
                           std::max(1.0, r0.segment(start[bi], rows).cwiseAbs().maxCoeff()) * (1.0 + cj) / kFdStep;
      for (int bj = 0; bj < 4; ++bj) {
        const int cols = start[bj + 1] - start[bj];
        if (cols == 0) continue;
        const Eigen::MatrixXd block = J.block(start[bi], start[bj], rows, cols);
        const Eigen::MatrixXd fd = J_fd.block(start[bi], start[bj], rows, cols);
        EXPECT_LE((fd - block).cwiseAbs().maxCoeff(), kFdRelTolerance * block.cwiseAbs().maxCoeff() + floor)
            << "block (" << bi << ", " << bj << ")";
      }
    }
  }
}

TEST(GglResidual, NonFiniteStateIsReportedByResidualAndJacobian) {
  // Without a scan of the assembled values, a NaN coordinate must still be reported: the
  // element blocks are checked one by one.
  const Model model = PendulumWithJoints(0.0);
  const Assembly assembly(model);
  GglSystem ggl(assembly);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(ggl.size()), yp = y, r(ggl.size());
  y.head(ggl.num_q()) = model.reference();
  std::vector<double> values(static_cast<std::size_t>(ggl.pattern().nnz()));
  ASSERT_TRUE(ggl.Jacobian(0.1, 100.0, y, values));
  y(NodeDof(2, kSlopeX + 1)) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ggl.Residual(0.1, y, yp, r));
  EXPECT_FALSE(ggl.Jacobian(0.1, 100.0, y, values));
  // The tangent alone reports the element block.
  std::vector<double> kvals(static_cast<std::size_t>(assembly.qq_pattern().nnz()), 0.0);
  const Eigen::VectorXd q = y.head(ggl.num_q()), v = Eigen::VectorXd::Zero(ggl.num_q());
  EXPECT_FALSE(assembly.AddTangent({0.1, 1.0}, q, v, 1.0, 0.0, 0.0, kvals));
}

}  // namespace
}  // namespace ancf
