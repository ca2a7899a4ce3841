// Torsion lock: the generic checks, zero after turning the node frame about its y or z axis but
// not about the beam axis x (Phi = sin of the twist angle), and argument validation.
#include "constraints/torsion_lock.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "test/constraints/constraint_checks.hpp"

namespace ancf {
namespace {

constexpr int kNode = 0;
// Absolute bound [-] on Phi for exactly perpendicular unit vectors after a rotation: a few
// roundings of O(1) products.
constexpr double kRoundoff = 1e-15;

// q0 of node 0 with its frame turned by R0 and r_z stretched by 1.7 (the normal is r_z / |r_z|).
NodeVector TurnedReference(const Mat3& R0) {
  Eigen::VectorXd q = test::ReferenceCoordinates();
  test::RotateNodeFrame(q, kNode, R0);
  q.segment<3>(NodeDof(kNode, kSlopeZ)) *= 1.7;
  return q.segment<kNodeDofs>(NodeDof(kNode, 0));
}

// Remove the component of the r_y block of node 0 along the unit z0.
void ProjectSlopeY(Eigen::VectorXd& q, const Vec3& z0) {
  const Vec3 r_y = q.segment<3>(NodeDof(kNode, kSlopeY));
  q.segment<3>(NodeDof(kNode, kSlopeY)) = r_y - r_y.dot(z0) * z0;
}

TEST(TorsionLock, PassesGenericChecks) {
  std::mt19937 rng(5);
  const Mat3 R0 = test::Rotation(0.9, Vec3(0.3, -0.5, 1.0));
  const std::unique_ptr<Constraint> lock_owner = MakeTorsionLock(kNode, TurnedReference(R0));
  const Constraint& lock = *lock_owner;
  const Vec3 z0 = R0.col(2);
  // Phi_q = z0^T: the unit normal r_y must stay perpendicular to.
  const Vec3 normal = test::EvalJacobian(lock, test::ReferenceCoordinates(), {}).row(0).transpose();
  EXPECT_LT((normal - z0).norm(), kRoundoff);
  test::ConstraintCase k;
  // Consistent: r_y perpendicular to z0, its rate too; inconsistent: r_y tilted towards z0.
  k.q_consistent = test::RandomCoordinates(rng);
  ProjectSlopeY(k.q_consistent, z0);
  k.q_inconsistent = k.q_consistent;
  k.q_inconsistent.segment<3>(NodeDof(kNode, kSlopeY)) += 0.5 * z0;
  k.v_consistent = test::RandomCoordinates(rng);
  ProjectSlopeY(k.v_consistent, z0);
  test::CheckConstraint(lock, k);
}

TEST(TorsionLock, DependsOnlyOnTheSlopeY) {
  const std::unique_ptr<Constraint> lock_owner = MakeTorsionLock(kNode, TurnedReference(Mat3::Identity()));
  const Constraint& lock = *lock_owner;
  EXPECT_EQ(lock.kind(), "torsion-lock");
  EXPECT_NE(lock.Describe().find("node 0"), std::string::npos) << lock.Describe();
  EXPECT_EQ(lock.size(), 1);
  EXPECT_EQ(lock.dofs(), (std::vector<int>{NodeDof(kNode, 6), NodeDof(kNode, 7), NodeDof(kNode, 8)}));
  // Beam along x with section axis e_y: Phi = (r_y)_z.
  Eigen::VectorXd q = test::ReferenceCoordinates();
  q(NodeDof(kNode, kSlopeY + 2)) = 0.125;
  EXPECT_EQ(test::EvalPhi(lock, q, {})(0), 0.125);
}

TEST(TorsionLock, AllowsBendingRotationsButNotTwist) {
  // Reference frames: the identity and a general one.
  for (const Mat3& R0 : {Mat3(Mat3::Identity()), test::Rotation(2.1, Vec3(-0.4, 0.8, 0.2))}) {
    const std::unique_ptr<Constraint> lock_owner = MakeTorsionLock(kNode, TurnedReference(R0));
    const Constraint& lock = *lock_owner;
    for (double angle : {0.3, -1.2, 2.5}) {
      // About the node's y or z axis: Phi stays 0.
      for (int axis : {1, 2}) {
        Eigen::VectorXd q = test::ReferenceCoordinates();
        test::RotateNodeFrame(q, kNode, test::Rotation(angle, R0.col(axis)) * R0);
        EXPECT_LT(test::Violation(lock, q), kRoundoff) << "axis " << axis << " angle " << angle;
      }
      // About the beam axis x: Phi = sin(angle).
      Eigen::VectorXd q = test::ReferenceCoordinates();
      test::RotateNodeFrame(q, kNode, test::Rotation(angle, R0.col(0)) * R0);
      EXPECT_NEAR(test::EvalPhi(lock, q, {})(0), std::sin(angle), kRoundoff) << "twist " << angle;
    }
  }
}

TEST(TorsionLock, RejectsInvalidArguments) {
  const NodeVector q0 = TurnedReference(Mat3::Identity());
  test::ExpectInvalid([&] { MakeTorsionLock(-1, q0); }, "node");
  NodeVector flat = q0;
  flat.segment<3>(kSlopeZ).setZero();
  test::ExpectInvalid([&] { MakeTorsionLock(0, flat); }, "r_z");
  NodeVector bad = q0;
  bad(1) = std::numeric_limits<double>::infinity();
  test::ExpectInvalid([&] { MakeTorsionLock(0, bad); }, "q0");
}

}  // namespace
}  // namespace ancf
