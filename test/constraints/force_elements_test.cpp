// Force elements: every kind's tangent (-dQ/dx and -dQ/dxdot) against central differences of its
// force, the conservative part against the gradient of its energy, the relative angle against
// a known rotation, and bad arguments naming their key.
#include "constraints/force_elements.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "engine/base/errors.hpp"
#include "test/constraints/constraint_checks.hpp"

namespace ancf {
namespace {

using test::Side;

Eigen::VectorXd Local(const ForceElement& f, const Eigen::VectorXd& q) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(f.dofs().size()));
  for (std::size_t i = 0; i < f.dofs().size(); ++i) x(static_cast<Eigen::Index>(i)) = q(f.dofs()[i]);
  return x;
}

Eigen::VectorXd Force(const ForceElement& f, const Eigen::VectorXd& x, const Eigen::VectorXd& xdot, const Instant& at) {
  Eigen::VectorXd Q(x.size());
  EXPECT_TRUE(f.CalcForce(x, xdot, at, Q)) << f.Describe();
  return Q;
}

// The tangent in x (wK = 1) and in xdot (wC = 1) against central differences of Q, and, when
// conservative (xdot = 0 and no time function), Q against -dE/dx.
void CheckForceElement(const ForceElement& f, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Instant& at,
                       bool conservative) {
  SCOPED_TRACE(f.Describe());
  const Eigen::VectorXd x = Local(f, q), xdot = Local(f, v);
  const Eigen::Index n = x.size();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n), C = Eigen::MatrixXd::Zero(n, n);
  ASSERT_TRUE(f.AddTangent(x, xdot, at, 1.0, 0.0, K));
  ASSERT_TRUE(f.AddTangent(x, xdot, at, 0.0, 1.0, C));
  Eigen::MatrixXd K_fd(n, n), C_fd(n, n);
  Eigen::VectorXd E_fd(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::VectorXd xp = x, xm = x, vp = xdot, vm = xdot;
    xp(k) += test::kFdStep;
    xm(k) -= test::kFdStep;
    vp(k) += test::kFdStep;
    vm(k) -= test::kFdStep;
    K_fd.col(k) = -(Force(f, xp, xdot, at) - Force(f, xm, xdot, at)) / (2.0 * test::kFdStep);
    C_fd.col(k) = -(Force(f, x, vp, at) - Force(f, x, vm, at)) / (2.0 * test::kFdStep);
    E_fd(k) = (f.Energy(xp) - f.Energy(xm)) / (2.0 * test::kFdStep);
  }
  EXPECT_LE(test::MaxAbs(K - K_fd), test::kFdRelTolerance * std::max(1.0, test::MaxAbs(K)));
  EXPECT_LE(test::MaxAbs(C - C_fd), test::kFdRelTolerance * std::max(1.0, test::MaxAbs(C)));
  if (conservative) {
    const Eigen::VectorXd Q = Force(f, x, Eigen::VectorXd::Zero(n), at);
    EXPECT_LE(test::MaxAbs(Q + E_fd), test::kFdRelTolerance * std::max(1.0, test::MaxAbs(Q)));
  }
}

// A deformed state near a turned reference: nodes 0 and 2 of the test beam, their frames
// turned and sheared, with random velocities.
struct Configuration {
  Eigen::VectorXd q0, q, v;
};
Configuration Deformed(std::mt19937& rng) {
  Configuration c;
  c.q0 = test::ReferenceCoordinates();
  test::RotateNodeFrame(c.q0, 0, test::Rotation(0.4, Vec3(1.0, 2.0, 0.5)));
  test::RotateNodeFrame(c.q0, 2, test::Rotation(-0.3, Vec3(0.2, 1.0, -1.0)));
  c.q = c.q0 + 0.1 * test::RandomCoordinates(rng);
  c.v = test::RandomCoordinates(rng);
  return c;
}

TEST(ForceElements, TangentsMatchFiniteDifferencesBetweenNodesAndToGround) {
  std::mt19937 rng(11);
  for (const bool to_ground : {false, true}) {
    const Configuration c = Deformed(rng);
    const JointSide i = Side(c.q0, 0), j = to_ground ? JointSide{} : Side(c.q0, 2);
    const Instant at{0.3, 1.0};

    SpringDamperSpec spring{i, j, Vec3(0.1, 0.2, -0.1), Vec3(1.3, -0.4, 0.3), 250.0, 3.0, 0.9};
    CheckForceElement(*MakeSpringDamper(spring), c.q, c.v, at, false);
    spring.damping = 0.0;
    CheckForceElement(*MakeSpringDamper(spring), c.q, c.v, at, true);

    RotationalSpringDamperSpec rotational{i, j, Vec3(0.3, -1.0, 2.0), 40.0, 0.7};
    CheckForceElement(*MakeRotationalSpringDamper(rotational), c.q, c.v, at, false);
    rotational.damping = 0.0;
    CheckForceElement(*MakeRotationalSpringDamper(rotational), c.q, c.v, at, true);

    const TorqueSpec torque{i, j, Vec3(1.0, 0.5, -0.2), 12.0, TimeFunction::Harmonic(1.0, 2.0, 0.3, 0.5)};
    CheckForceElement(*MakeTorque(torque), c.q, c.v, at, false);
  }
}

TEST(ForceElements, RelativeAngleIsTheRotationAboutTheAxis) {
  // Node 0 turned by theta about the axis relative to node 2 (and to the ground): theta back, in
  // (-pi, pi].
  const Eigen::VectorXd q0 = test::ReferenceCoordinates();
  const Vec3 axis(0.2, -0.5, 1.0);
  for (const double theta : {0.0, 0.7, -2.5, 3.1}) {
    for (const bool to_ground : {false, true}) {
      const RelativeAngle angle(Side(q0, 0), to_ground ? JointSide{} : Side(q0, 2), axis);
      Eigen::VectorXd q = q0;
      test::RotateNodeFrame(q, 0, test::Rotation(theta, axis));
      // A common rotation of both sides leaves the relative angle alone.
      if (!to_ground) {
        test::RotateNodeFrame(q, 0, test::Rotation(0.9, Vec3(1.0, 1.0, 0.0)));
        test::RotateNodeFrame(q, 2, test::Rotation(0.9, Vec3(1.0, 1.0, 0.0)));
      }
      Eigen::VectorXd x(angle.num_dofs());
      x.head<kNodeDofs>() = q.segment<kNodeDofs>(NodeDof(0, 0));
      if (!to_ground) x.tail<kNodeDofs>() = q.segment<kNodeDofs>(NodeDof(2, 0));
      EXPECT_NEAR(angle.Value(x), theta, 1e-14) << theta;
    }
  }
}

TEST(ForceElements, SpringPullsAlongTheLineWithHookesLaw) {
  // Points 1 m apart, free length 0.8 m, stretching at 0.5 m/s: |f| = k 0.2 + c 0.5 along the line.
  const Eigen::VectorXd q0 = test::ReferenceCoordinates();
  SpringDamperSpec spec{Side(q0, 0), JointSide{}, q0.segment<3>(0), q0.segment<3>(0) + Vec3(0.0, 1.0, 0.0), 100.0,
                        4.0,         0.8};
  const auto spring = MakeSpringDamper(spec);
  const Eigen::VectorXd x = Local(*spring, q0);
  Eigen::VectorXd xdot = Eigen::VectorXd::Zero(x.size());
  xdot(1) = -0.5;
  const Eigen::VectorXd Q = Force(*spring, x, xdot, {});
  EXPECT_NEAR(Q(1), 100.0 * 0.2 + 4.0 * 0.5, 1e-12);
  EXPECT_NEAR(Q.head<3>().norm(), std::abs(Q(1)), 1e-12);
  EXPECT_NEAR(spring->Energy(x), 0.5 * 100.0 * 0.04, 1e-14);
}

TEST(ForceElements, BadArgumentsNameTheirKey) {
  const Eigen::VectorXd q0 = test::ReferenceCoordinates();
  const JointSide i = Side(q0, 0), j = Side(q0, 2);
  const auto key_of = [](auto&& make) {
    try {
      make();
    } catch (const InvalidParameter& e) {
      return e.key();
    }
    return std::string("(none)");
  };
  EXPECT_EQ(key_of([&] { MakeSpringDamper({i, j, Vec3::Zero(), Vec3::UnitX(), -1.0, 0.0, -1.0}); }), "stiffness");
  EXPECT_EQ(key_of([&] { MakeSpringDamper({i, j, Vec3::Zero(), Vec3::UnitX(), 1.0, NAN, -1.0}); }), "damping");
  EXPECT_EQ(key_of([&] { MakeSpringDamper({i, j, Vec3::Zero(), Vec3::UnitX(), 0.0, 0.0, -1.0}); }), "stiffness");
  EXPECT_EQ(key_of([&] { MakeSpringDamper({i, j, Vec3::UnitX(), Vec3::UnitX(), 1.0, 0.0, -1.0}); }), "point2");
  EXPECT_EQ(key_of([&] { MakeSpringDamper({i, j, Vec3::Zero(), Vec3::UnitX(), 1.0, 0.0, 0.0}); }), "length");
  EXPECT_EQ(key_of([&] { MakeSpringDamper({i, i, Vec3::Zero(), Vec3::UnitX(), 1.0, 0.0, -1.0}); }), "to");
  EXPECT_EQ(key_of([&] { MakeSpringDamper({JointSide{}, j, Vec3::Zero(), Vec3::UnitX(), 1.0, 0.0, -1.0}); }), "node");
  EXPECT_EQ(key_of([&] { MakeRotationalSpringDamper({i, j, Vec3::Zero(), 1.0, 0.0}); }), "axis");
  EXPECT_EQ(key_of([&] { MakeRotationalSpringDamper({i, j, Vec3::UnitZ(), 1.0, -2.0}); }), "damping");
  EXPECT_EQ(key_of([&] { MakeTorque({i, j, Vec3::UnitZ(), INFINITY, {}}); }), "torque");
  EXPECT_EQ(key_of([&] { MakeTorque({i, j, Vec3(NAN, 0.0, 0.0), 1.0, {}}); }), "axis");
}

}  // namespace
}  // namespace ancf
