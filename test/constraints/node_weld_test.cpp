// Weld of two nodes: the generic checks for both node orders, Phi = q_a - q_b with ascending
// dofs, and argument validation.
#include "constraints/node_weld.hpp"

#include <random>

#include <gtest/gtest.h>

#include "test/constraints/constraint_checks.hpp"

namespace ancf {
namespace {

TEST(NodeWeld, PassesGenericChecksForBothNodeOrders) {
  std::mt19937 rng(8);
  for (const auto& [a, b] : {std::pair<int, int>{1, 2}, std::pair<int, int>{2, 1}, std::pair<int, int>{0, 2}}) {
    const std::unique_ptr<Constraint> weld_owner = MakeNodeWeld(a, b);
    const Constraint& weld = *weld_owner;
    test::ConstraintCase k;
    // Consistent: equal coordinates and equal velocities of the two nodes.
    k.q_consistent = test::RandomCoordinates(rng);
    k.q_consistent.segment<kNodeDofs>(NodeDof(a, 0)) = k.q_consistent.segment<kNodeDofs>(NodeDof(b, 0));
    k.q_inconsistent = test::RandomCoordinates(rng);
    k.v_consistent = test::RandomCoordinates(rng);
    k.v_consistent.segment<kNodeDofs>(NodeDof(a, 0)) = k.v_consistent.segment<kNodeDofs>(NodeDof(b, 0));
    test::CheckConstraint(weld, k);
  }
}

TEST(NodeWeld, PhiIsCoordinatesOfAMinusCoordinatesOfB) {
  std::mt19937 rng(9);
  const std::unique_ptr<Constraint> weld_owner = MakeNodeWeld(2, 1);
  const Constraint& weld = *weld_owner;
  EXPECT_EQ(weld.kind(), "weld");
  EXPECT_EQ(weld.Describe(), "weld between nodes 2 and 1");
  EXPECT_EQ(weld.size(), kNodeDofs);
  ASSERT_EQ(weld.dofs().size(), static_cast<std::size_t>(2 * kNodeDofs));
  EXPECT_EQ(weld.dofs().front(), NodeDof(1, 0));
  EXPECT_EQ(weld.dofs().back(), NodeDof(2, kNodeDofs - 1));
  const Eigen::VectorXd q = test::RandomCoordinates(rng);
  const Eigen::VectorXd expected = q.segment<kNodeDofs>(NodeDof(2, 0)) - q.segment<kNodeDofs>(NodeDof(1, 0));
  EXPECT_EQ(test::MaxAbs(test::EvalPhi(weld, q, {}) - expected), 0.0);
  // Each coordinate of either node alone violates it.
  for (int c = 0; c < kNodeDofs; ++c) {
    Eigen::VectorXd moved = test::ReferenceCoordinates();
    moved.segment<kNodeDofs>(NodeDof(2, 0)) = moved.segment<kNodeDofs>(NodeDof(1, 0));
    moved(NodeDof(2, c)) += 0.1;
    EXPECT_GT(test::Violation(weld, moved), test::kViolationMin) << "component " << c;
  }
}

TEST(NodeWeld, RejectsInvalidArguments) {
  test::ExpectInvalid([] { MakeNodeWeld(-4, 0); }, "node_a");
  test::ExpectInvalid([] { MakeNodeWeld(0, -1); }, "node_b");
  test::ExpectInvalid([] { MakeNodeWeld(2, 2); }, "node_b");
}

}  // namespace
}  // namespace ancf
