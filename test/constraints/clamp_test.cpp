// Clamp: the generic checks, Phi = x - q0 with the identity Jacobian, and argument validation.
#include "constraints/clamp.hpp"

#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "test/constraints/constraint_checks.hpp"

namespace ancf {
namespace {

constexpr int kNode = 1;

// A clamp of node 1 at random coordinates q0.
NodeVector RandomNodeVector(std::mt19937& rng) {
  const Eigen::VectorXd q = test::RandomCoordinates(rng);
  return q.segment<kNodeDofs>(NodeDof(kNode, 0));
}

TEST(ClampConstraint, PassesGenericChecks) {
  std::mt19937 rng(1);
  const NodeVector q0 = RandomNodeVector(rng);
  const std::unique_ptr<Constraint> clamp_owner = MakeClamp(kNode, q0);
  const Constraint& clamp = *clamp_owner;
  test::ConstraintCase k;
  // Consistent: node 1 at q0, the other nodes anywhere; its velocity zero.
  k.q_consistent = test::RandomCoordinates(rng);
  k.q_consistent.segment<kNodeDofs>(NodeDof(kNode, 0)) = q0;
  k.q_inconsistent = test::RandomCoordinates(rng);
  k.v_consistent = test::RandomCoordinates(rng);
  k.v_consistent.segment<kNodeDofs>(NodeDof(kNode, 0)).setZero();
  test::CheckConstraint(clamp, k);
}

TEST(ClampConstraint, FixesAllTwelveCoordinatesOfItsNode) {
  std::mt19937 rng(2);
  const NodeVector q0 = RandomNodeVector(rng);
  const std::unique_ptr<Constraint> clamp_owner = MakeClamp(kNode, q0);
  const Constraint& clamp = *clamp_owner;
  EXPECT_EQ(clamp.kind(), "clamp");
  EXPECT_EQ(clamp.Describe(), "clamp at node 1");
  EXPECT_EQ(clamp.size(), kNodeDofs);
  EXPECT_EQ(clamp.nodes(), std::vector<int>{kNode});
  ASSERT_EQ(clamp.dofs().size(), static_cast<std::size_t>(kNodeDofs));
  EXPECT_EQ(clamp.dofs().front(), NodeDof(kNode, 0));
  EXPECT_EQ(clamp.dofs().back(), NodeDof(kNode, kNodeDofs - 1));
  // Phi = x - q0 exactly, one row per coordinate.
  const Eigen::VectorXd q = test::RandomCoordinates(rng);
  const Eigen::VectorXd expected = q.segment<kNodeDofs>(NodeDof(kNode, 0)) - q0;
  EXPECT_EQ(test::MaxAbs(test::EvalPhi(clamp, q, {}) - expected), 0.0);
  EXPECT_TRUE(test::EvalJacobian(clamp, q, {}).isIdentity(0.0));
  // Each coordinate alone violates it.
  for (int c = 0; c < kNodeDofs; ++c) {
    Eigen::VectorXd moved = test::ReferenceCoordinates();
    moved.segment<kNodeDofs>(NodeDof(kNode, 0)) = q0;
    moved(NodeDof(kNode, c)) += 0.1;
    EXPECT_GT(test::Violation(clamp, moved), test::kViolationMin) << "component " << c;
  }
}

TEST(ClampConstraint, RejectsInvalidArguments) {
  const NodeVector q0 = NodeVector::Zero();
  test::ExpectInvalid([&] { MakeClamp(-1, q0); }, "node");
  NodeVector bad = q0;
  bad(7) = std::numeric_limits<double>::quiet_NaN();
  test::ExpectInvalid([&] { MakeClamp(0, bad); }, "q0");
}

}  // namespace
}  // namespace ancf
