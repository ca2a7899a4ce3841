// Spherical joint to ground: the generic checks, the node frame turns freely while the position
// is held at the point, and argument validation.
#include "constraints/spherical_to_ground.hpp"

#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "test/constraints/constraint_checks.hpp"

namespace ancf {
namespace {

constexpr int kNode = 2;
const Vec3 kPoint(0.3, -0.2, 0.7);
// Absolute bound [m] on (p + d) - p - d for O(1) p, d: a few roundings.
constexpr double kRoundoff = 1e-15;

TEST(SphericalToGround, PassesGenericChecks) {
  std::mt19937 rng(3);
  const std::unique_ptr<Constraint> joint_owner = MakeSphericalToGround(kNode, kPoint);
  const Constraint& joint = *joint_owner;
  test::ConstraintCase k;
  // Consistent: node 2 at the point, everything else anywhere; its position velocity zero.
  k.q_consistent = test::RandomCoordinates(rng);
  k.q_consistent.segment<3>(NodeDof(kNode, kPosition)) = kPoint;
  k.q_inconsistent = test::RandomCoordinates(rng);
  k.v_consistent = test::RandomCoordinates(rng);
  k.v_consistent.segment<3>(NodeDof(kNode, kPosition)).setZero();
  test::CheckConstraint(joint, k);
}

TEST(SphericalToGround, HoldsThePositionAndLetsTheNodeFrameTurn) {
  const std::unique_ptr<Constraint> joint_owner = MakeSphericalToGround(kNode, kPoint);
  const Constraint& joint = *joint_owner;
  EXPECT_EQ(joint.kind(), "spherical");
  EXPECT_NE(joint.Describe().find("node 2"), std::string::npos) << joint.Describe();
  EXPECT_EQ(joint.dofs(), (std::vector<int>{NodeDof(kNode, 0), NodeDof(kNode, 1), NodeDof(kNode, 2)}));
  Eigen::VectorXd q = test::ReferenceCoordinates();
  q.segment<3>(NodeDof(kNode, kPosition)) = kPoint;
  // Any rotation of the node frame keeps Phi = 0.
  test::RotateNodeFrame(q, kNode, test::Rotation(1.1, Vec3(0.2, -1.0, 0.4)));
  EXPECT_EQ(test::Violation(joint, q), 0.0);
  // Phi = r - p.
  q(NodeDof(kNode, 1)) += 0.25;
  const Eigen::VectorXd phi = test::EvalPhi(joint, q, {});
  EXPECT_NEAR(phi(1), 0.25, kRoundoff);
  EXPECT_EQ(phi(0), 0.0);
  EXPECT_EQ(phi(2), 0.0);
}

TEST(SphericalToGround, RejectsInvalidArguments) {
  test::ExpectInvalid([] { MakeSphericalToGround(-3, kPoint); }, "node");
  test::ExpectInvalid([] { MakeSphericalToGround(0, Vec3(0.0, std::numeric_limits<double>::infinity(), 0.0)); },
                      "point p");
}

}  // namespace
}  // namespace ancf
