// Revolute joint to ground: the generic checks, the choice of the gradient parallel to the axis,
// rotations of the node frame about n allowed and about perpendicular axes not, and argument
// validation.
#include "constraints/revolute_to_ground.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "test/constraints/constraint_checks.hpp"

namespace ancf {
namespace {

constexpr int kNode = 1;
const Vec3 kPoint(0.5, 0.2, -0.1);
// Absolute bound [-] on Phi and on orthonormality after rotations of unit vectors: a few
// roundings of O(1) products.
constexpr double kRoundoff = 1e-14;

// q0 of node 1 at the point with its frame turned by R0.
NodeVector TurnedReference(const Mat3& R0) {
  Eigen::VectorXd q = test::ReferenceCoordinates();
  q.segment<3>(NodeDof(kNode, kPosition)) = kPoint;
  test::RotateNodeFrame(q, kNode, R0);
  return q.segment<kNodeDofs>(NodeDof(kNode, 0));
}

// The full coordinates with node 1 at q0.
Eigen::VectorXd WithNode(const NodeVector& q0) {
  Eigen::VectorXd q = test::ReferenceCoordinates();
  q.segment<kNodeDofs>(NodeDof(kNode, 0)) = q0;
  return q;
}

TEST(RevoluteToGround, PassesGenericChecks) {
  std::mt19937 rng(6);
  const Mat3 R0 = test::Rotation(1.3, Vec3(0.6, 0.1, -0.7));
  const Vec3 n = R0.col(1);
  const std::unique_ptr<Constraint> joint_owner = MakeRevoluteToGround(kNode, TurnedReference(R0), kPoint, 2.5 * n);
  const Constraint& joint = *joint_owner;
  test::ConstraintCase k;
  // Consistent: position at the point, r_y a multiple of n; velocities likewise.
  k.q_consistent = test::RandomCoordinates(rng);
  k.q_consistent.segment<3>(NodeDof(kNode, kPosition)) = kPoint;
  k.q_consistent.segment<3>(NodeDof(kNode, kSlopeY)) = 1.3 * n;
  k.q_inconsistent = test::RandomCoordinates(rng);
  k.v_consistent = test::RandomCoordinates(rng);
  k.v_consistent.segment<3>(NodeDof(kNode, kPosition)).setZero();
  k.v_consistent.segment<3>(NodeDof(kNode, kSlopeY)) = -0.4 * n;
  test::CheckConstraint(joint, k);
}

TEST(RevoluteToGround, SelectsTheGradientParallelToTheAxis) {
  const Mat3 R0 = test::Rotation(0.8, Vec3(1.0, 2.0, -0.5));
  const int offsets[] = {kSlopeX, kSlopeY, kSlopeZ};
  for (int i = 0; i < 3; ++i) {
    // Either orientation of the axis, any length.
    for (double sign : {1.0, -1.0}) {
      const std::unique_ptr<Constraint> joint_owner =
          MakeRevoluteToGround(kNode, TurnedReference(R0), kPoint, sign * 3.0 * R0.col(i));
      const Constraint& joint = *joint_owner;
      EXPECT_EQ(joint.kind(), "revolute");
      EXPECT_NE(joint.Describe().find("node 1"), std::string::npos) << joint.Describe();
      EXPECT_EQ(joint.dofs()[3] - NodeDof(kNode, 0), offsets[i]);  // the gradient held parallel
      EXPECT_EQ(joint.size(), 5);
      std::vector<int> dofs;
      for (int c = 0; c < 3; ++c) dofs.push_back(NodeDof(kNode, kPosition + c));
      for (int c = 0; c < 3; ++c) dofs.push_back(NodeDof(kNode, offsets[i] + c));
      EXPECT_EQ(joint.dofs(), dofs);
      // Rows 3, 4 of Phi_q are t1, t2: orthonormal and perpendicular to n.
      const Eigen::MatrixXd G = test::EvalJacobian(joint, WithNode(TurnedReference(R0)), {});
      const Vec3 t1 = G.block<1, 3>(3, 3).transpose(), t2 = G.block<1, 3>(4, 3).transpose();
      EXPECT_NEAR(t1.norm(), 1.0, kRoundoff);
      EXPECT_NEAR(t2.norm(), 1.0, kRoundoff);
      EXPECT_NEAR(t1.dot(t2), 0.0, kRoundoff);
      // Perpendicular to the given axis, and spanning the plane across it (|t1 x t2 . n| = 1).
      const Vec3 n = sign * R0.col(i);
      EXPECT_NEAR(t1.dot(n), 0.0, kRoundoff);
      EXPECT_NEAR(t2.dot(n), 0.0, kRoundoff);
      EXPECT_NEAR(std::abs(t1.cross(t2).dot(n)), 1.0, kRoundoff);
      EXPECT_TRUE(G.topLeftCorner(3, 3).isIdentity(0.0));
    }
  }
}

TEST(RevoluteToGround, AllowsRotationAboutTheAxisOnly) {
  // Axis along z of an unrotated node, and along y of a general node frame.
  const Mat3 R_general = test::Rotation(2.4, Vec3(-0.3, 0.9, 0.5));
  for (const auto& [R0, axis] : {std::pair<Mat3, int>{Mat3::Identity(), 2}, std::pair<Mat3, int>{R_general, 1}}) {
    const Vec3 n = R0.col(axis);
    const std::unique_ptr<Constraint> joint_owner = MakeRevoluteToGround(kNode, TurnedReference(R0), kPoint, n);
    const Constraint& joint = *joint_owner;
    EXPECT_LT(test::Violation(joint, WithNode(TurnedReference(R0))), kRoundoff);
    for (double angle : {0.4, -1.7, 3.0}) {
      // About n: Phi stays 0.
      Eigen::VectorXd q = WithNode(TurnedReference(R0));
      test::RotateNodeFrame(q, kNode, test::Rotation(angle, n));
      EXPECT_LT(test::Violation(joint, q), kRoundoff) << "about n, angle " << angle;
      // About the two perpendicular frame axes: the gradient leaves n by sin(angle).
      for (int other = 0; other < 3; ++other) {
        if (other == axis) continue;
        Eigen::VectorXd p = WithNode(TurnedReference(R0));
        test::RotateNodeFrame(p, kNode, test::Rotation(angle, R0.col(other)));
        const Eigen::VectorXd phi = test::EvalPhi(joint, p, {});
        EXPECT_LT(phi.head<3>().cwiseAbs().maxCoeff(), kRoundoff);
        EXPECT_NEAR(phi.tail<2>().norm(), std::abs(std::sin(angle)), kRoundoff) << "about axis " << other;
      }
    }
    // Moving the node off the point violates it; stretching the gradient along n does not.
    Eigen::VectorXd q = WithNode(TurnedReference(R0));
    q.segment<3>(NodeDof(kNode, 3 + 3 * axis)) *= 1.4;
    EXPECT_LT(test::Violation(joint, q), kRoundoff);
    q(NodeDof(kNode, 0)) += 0.05;
    EXPECT_GT(test::Violation(joint, q), test::kViolationMin);
  }
}

TEST(RevoluteToGround, RejectsInvalidArguments) {
  const NodeVector q0 = TurnedReference(Mat3::Identity());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  test::ExpectInvalid([&] { MakeRevoluteToGround(-2, q0, kPoint, Vec3::UnitZ()); }, "node");
  test::ExpectInvalid([&] { MakeRevoluteToGround(0, q0, kPoint, Vec3::Zero()); }, "axis n");
  test::ExpectInvalid([&] { MakeRevoluteToGround(0, q0, kPoint, Vec3(nan, 0.0, 1.0)); }, "axis n");
  // Not parallel to any gradient: diagonal, and tilted by 1e-6 rad (far above the 1e-9 tolerance).
  test::ExpectInvalid([&] { MakeRevoluteToGround(0, q0, kPoint, Vec3(1.0, 1.0, 0.0)); }, "axis n");
  test::ExpectInvalid([&] { MakeRevoluteToGround(0, q0, kPoint, Vec3(0.0, 1e-6, 1.0)); }, "axis n");
  test::ExpectInvalid(
      [&] { MakeRevoluteToGround(0, q0, Vec3(0.0, 0.0, -std::numeric_limits<double>::infinity()), Vec3::UnitZ()); },
      "point p");
  NodeVector bad = q0;
  bad(10) = nan;
  test::ExpectInvalid([&] { MakeRevoluteToGround(0, bad, kPoint, Vec3::UnitX()); }, "q0");
  // Within the tolerance the axis is accepted.
  EXPECT_NO_THROW(MakeRevoluteToGround(0, q0, kPoint, Vec3(0.0, 1e-12, 1.0)));
}

}  // namespace
}  // namespace ancf
