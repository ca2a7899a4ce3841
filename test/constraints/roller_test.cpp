// Roller: the generic checks for every choice of fixed components, one row per fixed component
// in ascending order, free sliding along the others, and argument validation.
#include "constraints/roller.hpp"

#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "test/constraints/constraint_checks.hpp"

namespace ancf {
namespace {

constexpr int kNode = 1;
const Vec3 kPoint(0.4, 0.1, -0.3);
// Absolute bound [m] on (p + d) - p - d for O(1) p, d: a few roundings.
constexpr double kRoundoff = 1e-15;

// The seven non-empty choices of fixed components.
std::vector<std::array<bool, 3>> AllChoices() {
  std::vector<std::array<bool, 3>> choices;
  for (int bits = 1; bits < 8; ++bits) choices.push_back({(bits & 1) != 0, (bits & 2) != 0, (bits & 4) != 0});
  return choices;
}

TEST(Roller, PassesGenericChecksForEveryChoiceOfComponents) {
  std::mt19937 rng(4);
  for (const std::array<bool, 3>& fixed : AllChoices()) {
    const std::unique_ptr<Constraint> roller_owner = MakeRoller(kNode, fixed, kPoint);
    const Constraint& roller = *roller_owner;
    test::ConstraintCase k;
    // Consistent: the fixed components at the point, their velocities zero.
    k.q_consistent = test::RandomCoordinates(rng);
    k.q_inconsistent = test::RandomCoordinates(rng);
    k.v_consistent = test::RandomCoordinates(rng);
    for (int c = 0; c < 3; ++c) {
      if (!fixed[static_cast<std::size_t>(c)]) continue;
      k.q_consistent(NodeDof(kNode, c)) = kPoint(c);
      k.v_consistent(NodeDof(kNode, c)) = 0.0;
    }
    test::CheckConstraint(roller, k);
  }
}

TEST(Roller, RowsMatchTheFixedComponents) {
  for (const std::array<bool, 3>& fixed : AllChoices()) {
    const std::unique_ptr<Constraint> roller_owner = MakeRoller(kNode, fixed, kPoint);
    const Constraint& roller = *roller_owner;
    EXPECT_EQ(roller.kind(), "roller");
    EXPECT_NE(roller.Describe().find("node 1"), std::string::npos) << roller.Describe();
    std::vector<int> components, dofs;
    for (int c = 0; c < 3; ++c) {
      if (!fixed[static_cast<std::size_t>(c)]) continue;
      components.push_back(c);
      dofs.push_back(NodeDof(kNode, c));
    }
    EXPECT_EQ(roller.size(), static_cast<int>(components.size()));
    std::vector<int> fixed_components;  // the coordinates' offsets in the node
    for (int dof : roller.dofs()) fixed_components.push_back(dof - NodeDof(kNode, 0));
    EXPECT_EQ(fixed_components, components);
    EXPECT_EQ(roller.dofs(), dofs);
    // Row i is r_c - p_c for c = components[i]: move each position component in turn.
    for (int c = 0; c < 3; ++c) {
      Eigen::VectorXd q = test::ReferenceCoordinates();
      q.segment<3>(NodeDof(kNode, kPosition)) = kPoint;
      q(NodeDof(kNode, c)) += 0.2;
      const Eigen::VectorXd phi = test::EvalPhi(roller, q, {});
      for (std::size_t i = 0; i < components.size(); ++i) {
        EXPECT_NEAR(phi(static_cast<Eigen::Index>(i)), components[i] == c ? 0.2 : 0.0, kRoundoff)
            << "row " << i << " after moving component " << c;
      }
    }
  }
}

TEST(Roller, SlidesAlongTheFreeComponent) {
  // Fixed x and z: sliding along y and turning the node frame keep Phi = 0.
  const std::unique_ptr<Constraint> roller_owner = MakeRoller(kNode, {true, false, true}, kPoint);
  const Constraint& roller = *roller_owner;
  EXPECT_NE(roller.Describe().find("xz"), std::string::npos) << roller.Describe();
  Eigen::VectorXd q = test::ReferenceCoordinates();
  q.segment<3>(NodeDof(kNode, kPosition)) = kPoint + Vec3(0.0, 3.5, 0.0);
  test::RotateNodeFrame(q, kNode, test::Rotation(0.7, Vec3(1.0, 1.0, 0.0)));
  EXPECT_EQ(test::Violation(roller, q), 0.0);
}

TEST(Roller, RejectsInvalidArguments) {
  test::ExpectInvalid([] { MakeRoller(-1, {true, true, true}, kPoint); }, "node");
  test::ExpectInvalid([] { MakeRoller(0, {false, false, false}, kPoint); }, "fixed");
  test::ExpectInvalid([] { MakeRoller(0, {true, false, false}, Vec3(std::nan(""), 0.0, 0.0)); }, "point p");
}

}  // namespace
}  // namespace ancf
