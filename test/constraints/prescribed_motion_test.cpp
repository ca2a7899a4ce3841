// Prescribed motion: the generic checks (Phi_t and gamma against differences in t) for a ramp
// and a constant function, the closed forms of Phi, Phi_t and gamma with the load factor, and
// argument validation.
#include "constraints/prescribed_motion.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "test/constraints/constraint_checks.hpp"

namespace ancf {
namespace {

constexpr int kNode = 1;
constexpr int kComponent = 4;  // y of r_x
constexpr double kQ0 = 0.2;
constexpr double kAmplitude = 0.5;
const TimeFunction kRamp = TimeFunction::Ramp(0.2, 1.2);
// Absolute bound [m or -] on sums of a few O(1) products: a few roundings.
constexpr double kRoundoff = 1e-15;

// The prescribed value q0 + s A f(t) [m or -]: Phi = x - target, so the target is -Phi at x = 0.
double Target(const Constraint& motion, const Instant& at) {
  return -test::EvalPhi(motion, Eigen::VectorXd::Zero(test::kTestNodes * kNodeDofs), at)(0);
}

TEST(PrescribedMotion, PassesGenericChecksForEveryKindOfTimeFunction) {
  std::mt19937 rng(10);
  // Inside the ramp (f' != 0) with a partial load factor, after it, a constant function, and
  // functions with f'' != 0 (the time derivatives of Phi_t enter the acceleration level).
  const Instant instants[] = {{0.7, 0.6}, {1.5, 1.0}, {0.3, 1.0}, {0.45, 1.0}, {0.8, 1.0}, {0.3, 1.0}, {0.6, 1.0}};
  const TimeFunction functions[] = {kRamp,
                                    kRamp,
                                    TimeFunction::Constant(),
                                    TimeFunction::Harmonic(0.8, 1.5, 0.3, 0.1),
                                    TimeFunction::SmoothStep(0.2, 1.2),
                                    TimeFunction::Table({0.0, 0.5, 1.0}, {0.0, 1.0, 0.4}),
                                    TimeFunction::Expression("t^3")};
  // Largest |f''''|: A w^4 for the harmonic, 360 / (t1 - t0)^4 for the quintic step, 0 for the
  // piecewise cubic table and t^3.
  const double w = 2.0 * std::numbers::pi * 1.5;
  const double f_tttt[] = {0.0, 0.0, 0.0, 0.8 * w * w * w * w, 360.0, 0.0, 0.0};
  for (std::size_t i = 0; i < std::size(functions); ++i) {
    const std::unique_ptr<Constraint> motion_owner =
        MakePrescribedMotion(kNode, kComponent, kQ0, kAmplitude, functions[i]);
    const Constraint& motion = *motion_owner;
    const Instant at = instants[i];
    test::ConstraintCase k;
    k.at = at;
    k.rheonomic = true;
    k.phi_tttt = at.scale * std::abs(kAmplitude) * f_tttt[i];
    // Consistent: the coordinate on its target, moving at its prescribed rate.
    const int dof = NodeDof(kNode, kComponent);
    k.q_consistent = test::RandomCoordinates(rng);
    k.q_consistent(dof) = Target(motion, at);
    k.q_inconsistent = k.q_consistent;
    k.q_inconsistent(dof) += 0.1;
    k.v_consistent = test::RandomCoordinates(rng);
    k.v_consistent(dof) = at.scale * kAmplitude * functions[i].Rate(at.t);
    test::CheckConstraint(motion, k);
  }
}

TEST(PrescribedMotion, FollowsTheScaledTimeFunction) {
  const std::unique_ptr<Constraint> motion_owner = MakePrescribedMotion(kNode, kComponent, kQ0, kAmplitude, kRamp);
  const Constraint& motion = *motion_owner;
  EXPECT_EQ(motion.kind(), "prescribed");
  EXPECT_NE(motion.Describe().find("node 1"), std::string::npos) << motion.Describe();
  EXPECT_NE(motion.Describe().find("ramp(0.2,1.2)"), std::string::npos) << motion.Describe();
  EXPECT_EQ(motion.dofs(), std::vector<int>{NodeDof(kNode, kComponent)});
  Eigen::VectorXd q = test::ReferenceCoordinates();
  q(NodeDof(kNode, kComponent)) = 0.3;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(q.size());
  // Halfway through the ramp with load factor 0.6: f = 0.5, f' = 1 / (1 s).
  const Instant at{0.7, 0.6};
  EXPECT_NEAR(Target(motion, at), kQ0 + 0.6 * kAmplitude * 0.5, kRoundoff);
  EXPECT_NEAR(test::EvalPhi(motion, q, at)(0), 0.3 - kQ0 - 0.6 * kAmplitude * 0.5, kRoundoff);
  EXPECT_NEAR(test::EvalPhiT(motion, q, at)(0), -0.6 * kAmplitude, kRoundoff);
  EXPECT_EQ(test::EvalGamma(motion, q, v, at)(0), 0.0);
  EXPECT_EQ(test::EvalJacobian(motion, q, at)(0, 0), 1.0);
  // Before the ramp and with load factor 0: the coordinate rests at q0.
  EXPECT_EQ(Target(motion, {0.1, 1.0}), kQ0);
  EXPECT_EQ(Target(motion, {0.7, 0.0}), kQ0);
  EXPECT_EQ(test::EvalPhiT(motion, q, {0.1, 1.0})(0), 0.0);
  // After the ramp: q0 + s A, at rest.
  EXPECT_NEAR(Target(motion, {2.0, 1.0}), kQ0 + kAmplitude, kRoundoff);
  EXPECT_EQ(test::EvalPhiT(motion, q, {2.0, 1.0})(0), 0.0);
}

TEST(PrescribedMotion, AddressesEveryNodalCoordinate) {
  for (int c = 0; c < kNodeDofs; ++c) {
    const std::unique_ptr<Constraint> motion_owner = MakePrescribedMotion(2, c, 0.0, 1.0, TimeFunction::Constant());
    const Constraint& motion = *motion_owner;
    EXPECT_EQ(motion.dofs(), std::vector<int>{NodeDof(2, c)});
    EXPECT_EQ(motion.nodes(), std::vector<int>{2});
  }
}

TEST(PrescribedMotion, RejectsInvalidArguments) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  test::ExpectInvalid([] { MakePrescribedMotion(-1, 0, kQ0, kAmplitude, kRamp); }, "node");
  test::ExpectInvalid([] { MakePrescribedMotion(0, -1, kQ0, kAmplitude, kRamp); }, "component");
  test::ExpectInvalid([] { MakePrescribedMotion(0, kNodeDofs, kQ0, kAmplitude, kRamp); }, "component");
  test::ExpectInvalid([&] { MakePrescribedMotion(0, 0, nan, kAmplitude, kRamp); }, "q0");
  test::ExpectInvalid([] { MakePrescribedMotion(0, 0, kQ0, std::numeric_limits<double>::infinity(), kRamp); },
                      "amplitude");
  test::ExpectInvalid([] { MakePrescribedMotion(0, 0, kQ0, kAmplitude, TimeFunction::Ramp(1.0, 1.0)); },
                      "time function f");
}

}  // namespace
}  // namespace ancf
