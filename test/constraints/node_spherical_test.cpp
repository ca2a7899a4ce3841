// Node-to-node spherical joint: the generic checks for both node orders, Phi = r_a - r_b with
// ascending dofs, free node frames, and argument validation.
#include "constraints/node_spherical.hpp"

#include <random>

#include <gtest/gtest.h>

#include "test/constraints/constraint_checks.hpp"

namespace ancf {
namespace {

// Absolute bound [m] on (r + d) - r - d for O(1) r, d: a few roundings.
constexpr double kRoundoff = 1e-15;

TEST(NodeSpherical, PassesGenericChecksForBothNodeOrders) {
  std::mt19937 rng(7);
  for (const auto& [a, b] : {std::pair<int, int>{0, 2}, std::pair<int, int>{2, 0}, std::pair<int, int>{1, 2}}) {
    const std::unique_ptr<Constraint> joint_owner = MakeNodeSpherical(a, b);
    const Constraint& joint = *joint_owner;
    test::ConstraintCase k;
    // Consistent: r_a = r_b and equal position velocities.
    k.q_consistent = test::RandomCoordinates(rng);
    k.q_consistent.segment<3>(NodeDof(a, kPosition)) = k.q_consistent.segment<3>(NodeDof(b, kPosition));
    k.q_inconsistent = test::RandomCoordinates(rng);
    k.v_consistent = test::RandomCoordinates(rng);
    k.v_consistent.segment<3>(NodeDof(a, kPosition)) = k.v_consistent.segment<3>(NodeDof(b, kPosition));
    test::CheckConstraint(joint, k);
  }
}

TEST(NodeSpherical, PhiIsPositionOfAMinusPositionOfB) {
  const std::unique_ptr<Constraint> joint_owner = MakeNodeSpherical(2, 0);
  const Constraint& joint = *joint_owner;
  EXPECT_EQ(joint.kind(), "node-spherical");
  EXPECT_EQ(joint.Describe(), "spherical joint between nodes 2 and 0");
  EXPECT_EQ(joint.nodes(), (std::vector<int>{2, 0}));
  EXPECT_EQ(joint.dofs(), (std::vector<int>{0, 1, 2, NodeDof(2, 0), NodeDof(2, 1), NodeDof(2, 2)}));
  // Node 2 displaced by d from node 0: Phi = d; the frames turn freely.
  const Vec3 d(0.1, -0.2, 0.3);
  Eigen::VectorXd q = test::ReferenceCoordinates();
  q.segment<3>(NodeDof(2, kPosition)) = q.segment<3>(NodeDof(0, kPosition)) + d;
  test::RotateNodeFrame(q, 2, test::Rotation(0.9, Vec3(1.0, 0.0, 1.0)));
  EXPECT_LT((test::EvalPhi(joint, q, {}) - d).cwiseAbs().maxCoeff(), kRoundoff);
  q.segment<3>(NodeDof(2, kPosition)) -= d;
  EXPECT_LT(test::Violation(joint, q), kRoundoff);
}

TEST(NodeSpherical, RejectsInvalidArguments) {
  test::ExpectInvalid([] { MakeNodeSpherical(-1, 0); }, "node_a");
  test::ExpectInvalid([] { MakeNodeSpherical(0, -1); }, "node_b");
  test::ExpectInvalid([] { MakeNodeSpherical(1, 1); }, "node_b");
}

}  // namespace
}  // namespace ancf
