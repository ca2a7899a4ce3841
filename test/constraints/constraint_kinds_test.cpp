// All kinds through the aggregate header and the base interface: distinct kind names, the
// nodes they refer to, linearity, and the generic checks at the reference configuration.
#include "constraints/all.hpp"

#include <memory>
#include <set>

#include <gtest/gtest.h>

#include "test/constraints/constraint_checks.hpp"

namespace ancf {
namespace {

// One constraint of each kind on the straight reference beam, each satisfied there.
std::vector<std::unique_ptr<Constraint>> OneOfEachKind(const Eigen::VectorXd& q) {
  const NodeVector q1 = q.segment<kNodeDofs>(NodeDof(1, 0));
  const Vec3 r1 = q1.head<3>();
  std::vector<std::unique_ptr<Constraint>> all;
  all.push_back(MakeClamp(1, q1));
  all.push_back(MakeSphericalToGround(1, r1));
  all.push_back(MakeRoller(1, std::array<bool, 3>{false, true, true}, r1));
  all.push_back(MakeTorsionLock(1, q1));
  all.push_back(MakeRevoluteToGround(1, q1, r1, Vec3::UnitY()));
  all.push_back(MakeNodeSpherical(1, 2));
  all.push_back(MakeNodeWeld(1, 2));
  all.push_back(MakePrescribedMotion(1, 0, r1.x(), 0.1, TimeFunction::Ramp(0.0, 1.0)));
  return all;
}

TEST(ConstraintKinds, AreDistinctLinearAndSatisfiedAtTheReference) {
  Eigen::VectorXd q = test::ReferenceCoordinates();
  // Node 2 on top of node 1 so that the node-to-node kinds hold too.
  q.segment<kNodeDofs>(NodeDof(2, 0)) = q.segment<kNodeDofs>(NodeDof(1, 0));
  const std::vector<std::unique_ptr<Constraint>> all = OneOfEachKind(q);
  const std::set<std::string> expected = {"clamp",    "spherical",      "roller", "torsion-lock",
                                          "revolute", "node-spherical", "weld",   "prescribed"};
  std::set<std::string> kinds;
  for (const std::unique_ptr<Constraint>& c : all) {
    kinds.insert(c->kind());
    EXPECT_TRUE(c->is_linear()) << c->kind();
    EXPECT_NE(c->Describe().find("node"), std::string::npos) << c->Describe();
    EXPECT_EQ(c->nodes().front(), 1) << c->kind();
    // At t = 0 the ramp has not started, so every kind holds at the reference.
    EXPECT_LE(test::Violation(*c, q), test::kPhiZeroTolerance) << c->Describe();
    test::CheckDofs(*c);
  }
  EXPECT_EQ(kinds, expected);
}

}  // namespace
}  // namespace ancf
