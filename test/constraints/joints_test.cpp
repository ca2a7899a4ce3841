// Joints between bodies and to the ground: every kind through the generic checks (Phi = 0 on a
// consistent state, Phi_q, the Hessian, Phi_t, its q-derivative and gamma against finite
// differences), invariance under a common rigid motion, the drive's angle, and bad arguments.
#include "constraints/joints.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/QR>
#include <gtest/gtest.h>

#include "engine/base/errors.hpp"
#include "test/constraints/constraint_checks.hpp"

namespace ancf {
namespace {

// Newton steps and the |Phi| they must reach [m or -] when projecting a state onto Phi = 0.
constexpr int kProjectionSteps = 30;
constexpr double kProjectionTolerance = 1e-14;

using test::Side;

// The minimum-norm Gauss-Newton projection of q onto Phi(q, at) = 0 over the constraint's dofs.
Eigen::VectorXd Project(const Constraint& c, Eigen::VectorXd q, const Instant& at) {
  for (int step = 0; step < kProjectionSteps && test::Violation(c, q, at) > kProjectionTolerance; ++step) {
    const Eigen::MatrixXd G = test::EvalJacobian(c, q, at);
    const Eigen::VectorXd dx = G.completeOrthogonalDecomposition().solve(test::EvalPhi(c, q, at));
    for (std::size_t i = 0; i < c.dofs().size(); ++i) q(c.dofs()[i]) -= dx(static_cast<Eigen::Index>(i));
  }
  return q;
}

// v with Phi_q v + Phi_t = 0: the least change of v over the constraint's dofs.
Eigen::VectorXd Consistent(const Constraint& c, const Eigen::VectorXd& q, Eigen::VectorXd v, const Instant& at) {
  const Eigen::MatrixXd G = test::EvalJacobian(c, q, at);
  const Eigen::VectorXd r = G * test::Gather(c, v) + test::EvalPhiT(c, q, at);
  const Eigen::VectorXd dv = G.completeOrthogonalDecomposition().solve(r);
  for (std::size_t i = 0; i < c.dofs().size(); ++i) v(c.dofs()[i]) -= dv(static_cast<Eigen::Index>(i));
  return v;
}

// d(Phi_t)/dx against central differences of Phi_t in x.
void CheckPhiTJacobian(const Constraint& c, const Eigen::VectorXd& q, const Instant& at) {
  const auto nd = static_cast<Eigen::Index>(c.dofs().size());
  Eigen::MatrixXd G_t(c.size(), nd);
  c.CalcPhiTJacobian(test::Gather(c, q), at, G_t);
  Eigen::MatrixXd fd(c.size(), nd);
  for (Eigen::Index k = 0; k < nd; ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp(c.dofs()[static_cast<std::size_t>(k)]) += test::kFdStep;
    qm(c.dofs()[static_cast<std::size_t>(k)]) -= test::kFdStep;
    fd.col(k) = (test::EvalPhiT(c, qp, at) - test::EvalPhiT(c, qm, at)) / (2.0 * test::kFdStep);
  }
  EXPECT_LE(test::MaxAbs(G_t - fd), test::kFdRelTolerance * std::max(1.0, test::MaxAbs(G_t))) << c.Describe();
  if (!c.phi_t_depends_on_q()) {
    EXPECT_EQ(test::MaxAbs(G_t), 0.0) << c.Describe();
  }
}

// A joint of the given type between nodes 0 and 2 (or node 0 and the ground) of a deformed,
// turned reference, checked on a consistent state near it.
// node i and j (ignored to ground): 0 and 2, or 2 and 0 (the constraint then orders its nodes).
void CheckKind(JointSpec spec, bool to_ground, std::mt19937& rng, int i = 0, int j = 2) {
  SCOPED_TRACE(std::string(JointTypeName(spec.type)) +
               (to_ground ? " to ground" : " between nodes " + std::to_string(i) + " and " + std::to_string(j)));
  // A reference with non-orthonormal, turned node frames (as a deformed beam's) so that marker
  // offsets use all three gradients.
  Eigen::VectorXd q0 = test::ReferenceCoordinates();
  test::RotateNodeFrame(q0, 0, test::Rotation(0.4, Vec3(1.0, 2.0, 0.5)));
  test::RotateNodeFrame(q0, 2, test::Rotation(-0.7, Vec3(0.3, -1.0, 2.0)));
  q0.segment<3>(NodeDof(0, kSlopeY)) *= 1.1;
  q0.segment<3>(NodeDof(2, kSlopeX)) += Vec3(0.05, -0.02, 0.03);
  spec.node = Side(q0, i);
  if (!to_ground) spec.to = Side(q0, j);
  spec.point = Vec3(0.3, 0.2, -0.1);
  const std::unique_ptr<Constraint> joint = MakeJoint(spec);
  const Instant at{0.35, 1.0};
  test::ConstraintCase k;
  k.at = at;
  k.rheonomic = spec.driven;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q = q0;
  for (Eigen::Index i = 0; i < q.size(); ++i) q(i) += 0.05 * u(rng);
  k.q_consistent = Project(*joint, q, at);
  ASSERT_LE(test::Violation(*joint, k.q_consistent, at), kProjectionTolerance);
  k.q_inconsistent = k.q_consistent;
  for (int dof : joint->dofs()) k.q_inconsistent(dof) += 0.1 * u(rng);
  k.v_consistent = Consistent(*joint, k.q_consistent, test::RandomCoordinates(rng), at);
  // The drives' functions are smooth and slow: sin t and (t^2)/2 have |f''''| <= 1.
  k.phi_tttt = spec.driven ? 10.0 : 0.0;
  test::CheckConstraint(*joint, k);
  const Eigen::VectorXd q_random = test::RandomCoordinates(rng);
  for (const Eigen::VectorXd* state :
       std::initializer_list<const Eigen::VectorXd*>{&k.q_consistent, &k.q_inconsistent, &q_random}) {
    CheckPhiTJacobian(*joint, *state, at);
  }
  // Satisfied at the reference (the drives start at 0).
  if (!spec.driven) {
    EXPECT_LE(test::Violation(*joint, q0, {0.0, 1.0}), test::kPhiZeroTolerance);
  }
}

const JointType kTypes[] = {JointType::kSpherical, JointType::kRevolute, JointType::kCylindrical, JointType::kPrismatic,
                            JointType::kUniversal, JointType::kFixed,    JointType::kDistance};

TEST(Joints, EveryKindPassesGenericChecksBetweenNodesAndToGround) {
  std::mt19937 rng(15);
  for (JointType type : kTypes) {
    for (bool to_ground : {false, true}) {
      JointSpec spec;
      spec.type = type;
      spec.axis = Vec3(0.2, 0.1, 1.0);
      spec.axis2 = spec.axis.cross(Vec3::UnitX());
      CheckKind(spec, to_ground, rng);
      if (!to_ground) CheckKind(spec, to_ground, rng, 2, 0);
    }
  }
}

TEST(Joints, DrivesPassGenericChecksWithPhiTDependingOnQ) {
  std::mt19937 rng(16);
  for (JointType type : {JointType::kRevolute, JointType::kPrismatic}) {
    for (bool to_ground : {false, true}) {
      JointSpec spec;
      spec.type = type;
      spec.axis = Vec3(0.2, 0.1, 1.0);
      spec.driven = true;
      spec.drive = type == JointType::kRevolute ? TimeFunction::Expression("sin(t)", "cos(t)", "-sin(t)")
                                                : TimeFunction::Expression("t^2/2", "t", "1");
      CheckKind(spec, to_ground, rng);
    }
  }
}

// Every row is unchanged when both sides move rigidly together (the joint does not see a
// common motion), and only the relative motion the joint allows leaves Phi = 0.
TEST(Joints, RowsAreInvariantUnderACommonRigidMotion) {
  const Eigen::VectorXd q0 = test::ReferenceCoordinates();
  const Mat3 R = test::Rotation(1.1, Vec3(0.3, 0.5, -1.0));
  const Vec3 shift(0.4, -0.3, 0.8);
  Eigen::VectorXd q = q0;
  for (int node = 0; node < test::kTestNodes; ++node) {
    q.segment<3>(NodeDof(node, kPosition)) = R * q0.segment<3>(NodeDof(node, kPosition)) + shift;
    test::RotateNodeFrame(q, node, R);
  }
  for (JointType type : kTypes) {
    JointSpec spec;
    spec.type = type;
    spec.node = Side(q0, 0);
    spec.to = Side(q0, 2);
    spec.point = Vec3(0.6, 0.1, 0.0);
    spec.axis = Vec3::UnitZ();
    spec.axis2 = Vec3::UnitY();
    const std::unique_ptr<Constraint> joint = MakeJoint(spec);
    EXPECT_LE(test::Violation(*joint, q), 1e-14) << joint->Describe();
  }
}

TEST(Joints, RevoluteDriveTurnsNodeRelativeToItsPartnerByTheAngle) {
  // Node 0 turned by theta about z through the joint point, node 2 at rest: the drive row is
  // zero for the angle theta and not for another.
  const Eigen::VectorXd q0 = test::ReferenceCoordinates();
  const Vec3 point(0.5, 0.0, 0.0);
  const double theta = 0.8;
  const Mat3 R = test::Rotation(theta, Vec3::UnitZ());
  Eigen::VectorXd q = q0;
  q.segment<3>(NodeDof(0, kPosition)) = point + R * (q0.segment<3>(NodeDof(0, kPosition)) - point);
  test::RotateNodeFrame(q, 0, R);
  JointSpec spec;
  spec.type = JointType::kRevolute;
  spec.node = Side(q0, 0);
  spec.to = Side(q0, 2);
  spec.point = point;
  spec.axis = Vec3::UnitZ();
  spec.driven = true;
  spec.drive = TimeFunction::Harmonic(theta, 0.0, std::numbers::pi / 2, 0.0);  // theta for every t
  EXPECT_LE(test::Violation(*MakeJoint(spec), q), 1e-15);
  spec.drive = TimeFunction::Harmonic(-theta, 0.0, std::numbers::pi / 2, 0.0);
  EXPECT_GT(test::Violation(*MakeJoint(spec), q), 0.5);
}

TEST(Joints, PrismaticDriveMovesNodeAlongTheAxis) {
  const Eigen::VectorXd q0 = test::ReferenceCoordinates();
  Eigen::VectorXd q = q0;
  const Vec3 axis = Vec3(1.0, 1.0, 0.0).normalized();
  q.segment<3>(NodeDof(0, kPosition)) += 0.25 * axis;
  JointSpec spec;
  spec.type = JointType::kPrismatic;
  spec.node = Side(q0, 0);
  spec.point = Vec3(0.0, 0.0, 0.0);
  spec.axis = axis;
  spec.driven = true;
  spec.drive = TimeFunction::Harmonic(0.25, 0.0, std::numbers::pi / 2, 0.0);
  EXPECT_LE(test::Violation(*MakeJoint(spec), q), 1e-15);
  EXPECT_TRUE(MakeJoint(spec)->is_linear());  // to ground
}

TEST(Joints, BadArgumentsNameTheirKey) {
  const Eigen::VectorXd q0 = test::ReferenceCoordinates();
  const auto key_of = [&](auto edit) {
    JointSpec spec;
    spec.type = JointType::kRevolute;
    spec.node = Side(q0, 0);
    spec.to = Side(q0, 1);
    edit(spec);
    try {
      MakeJoint(spec);
    } catch (const InvalidParameter& e) {
      return e.key() + ": " + e.what();
    }
    return std::string();
  };
  EXPECT_NE(key_of([](JointSpec& s) { s.axis = Vec3::Zero(); }).find("axis: revolute joint axis = (0,0,0)"),
            std::string::npos);
  EXPECT_NE(key_of([&](JointSpec& s) { s.to = Side(q0, 0); }).find("to: revolute joint to = node 0"),
            std::string::npos);
  EXPECT_NE(key_of([](JointSpec& s) {
              s.type = JointType::kUniversal;
              s.axis2 = Vec3(1.0, 0.0, 0.5);
            }).find("axis2: universal joint axis2 = (1,0,0.5)"),
            std::string::npos);
  EXPECT_NE(key_of([](JointSpec& s) {
              s.type = JointType::kSpherical;
              s.driven = true;
            }).find("angle: spherical joint: only revolute"),
            std::string::npos);
  EXPECT_NE(key_of([](JointSpec& s) {
              s.type = JointType::kDistance;
              s.point = Vec3::Zero();
            }).find("length: distance joint length = 0 m"),
            std::string::npos);
  EXPECT_NE(key_of([](JointSpec& s) { s.node = JointSide{}; }).find("node: revolute joint node = ground"),
            std::string::npos);
  EXPECT_NE(key_of([&](JointSpec& s) {
              s.to = Side(q0, 1);
              s.to.q0.segment<3>(kSlopeZ) = s.to.q0.segment<3>(kSlopeX);
            }).find("to: joint side node 1: its reference axes are singular"),
            std::string::npos);
}

}  // namespace
}  // namespace ancf
