// Rigid bodies in natural coordinates: the mass block of a box against its inertia, kinetic
// energy and gravity through the assembly, the rigidity constraint through the generic checks,
// and the validation of mass, inertia and axes.
#include "engine/model/rigid_body.hpp"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/assembly/assembly.hpp"
#include "engine/base/errors.hpp"
#include "engine/model/model.hpp"
#include "test/constraints/constraint_checks.hpp"

namespace ancf {
namespace {

// Round-off bound on sums of a few products of order-one numbers [-].
constexpr double kRoundoff = 1e-13;

// A uniform box of mass m and sides a, b, c along its body axes.
RigidBodySpec Box(double m, double a, double b, double c) {
  RigidBodySpec spec;
  spec.name = "box";
  spec.mass = m;
  spec.inertia = Mat3::Zero();
  spec.inertia.diagonal() << m * (b * b + c * c) / 12.0, m * (a * a + c * c) / 12.0, m * (a * a + b * b) / 12.0;
  return spec;
}

TEST(RigidBody, MassBlockOfABoxIsItsSecondMoments) {
  const RigidBodySpec box = Box(3.0, 0.4, 0.2, 0.1);
  const Eigen::Matrix4d J = RigidBodyMassBlock(box);
  EXPECT_EQ(J(0, 0), 3.0);
  EXPECT_EQ(J.row(0).tail<3>().norm(), 0.0);
  EXPECT_NEAR(J(1, 1), 3.0 * 0.4 * 0.4 / 12.0, kRoundoff);
  EXPECT_NEAR(J(2, 2), 3.0 * 0.2 * 0.2 / 12.0, kRoundoff);
  EXPECT_NEAR(J(3, 3), 3.0 * 0.1 * 0.1 / 12.0, kRoundoff);
}

// 1/2 v^T M v of a body translating at V and spinning at w equals 1/2 m V^2 + 1/2 w^T I w (the
// inertia in global axes), for a body whose axes are turned and whose inertia is not diagonal.
TEST(RigidBody, KineticEnergyAndGravityThroughTheAssembly) {
  RigidBodySpec spec = Box(2.0, 0.5, 0.3, 0.2);
  spec.inertia(0, 1) = spec.inertia(1, 0) = -0.004;
  spec.position = Vec3(1.0, 2.0, -0.5);
  spec.x_axis = Vec3(1.0, 1.0, 0.0);
  spec.y_axis = Vec3(0.0, 1.0, 1.0);
  Model model;
  const int index = model.AddRigidBody(spec);
  model.AddGravity({Vec3(0.0, -9.81, 0.0), {}});
  const RigidBody& body = model.rigid_bodies()[static_cast<std::size_t>(index)];
  EXPECT_EQ(model.num_nodes(), 1);
  EXPECT_EQ(model.mass(), 2.0);
  ASSERT_EQ(model.constraints().size(), 1u);
  EXPECT_EQ(model.constraints()[0]->kind(), "rigid-body");
  const Assembly assembly(model);
  const Vec3 V(0.3, -0.2, 0.5), w(1.5, -2.0, 0.7);
  Eigen::VectorXd v(12);
  v.head<3>() = V;
  for (int k = 0; k < 3; ++k) v.segment<3>(3 + 3 * k) = w.cross(body.frame.col(k));
  const Mat3 I_global = body.frame * spec.inertia * body.frame.transpose();
  EXPECT_NEAR(assembly.KineticEnergy(v), 0.5 * 2.0 * V.squaredNorm() + 0.5 * w.dot(I_global * w), kRoundoff);
  // Gravity on r alone: m g; its potential -m g . r.
  Eigen::VectorXd Q(12);
  ASSERT_TRUE(assembly.CalcExternalForces({}, model.reference(), Q));
  EXPECT_NEAR(Q(1), -2.0 * 9.81, kRoundoff);
  EXPECT_EQ(Q.norm(), std::abs(Q(1)));
  EXPECT_NEAR(assembly.GravityPotential({}, model.reference()), 2.0 * 9.81 * 2.0, kRoundoff);
}

TEST(RigidBody, PointMassAddsToThePositionOfItsNode) {
  Model model;
  TaperedBeamSpec beam;
  beam.elements = 1;
  model.AddTaperedBeam(beam);
  const double beam_mass = model.mass();
  model.AddPointMass(1, 0.7);
  model.AddGravity({Vec3(0.0, 0.0, -10.0), {}});
  EXPECT_NEAR(model.mass(), beam_mass + 0.7, kRoundoff);
  const Assembly assembly(model);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(24);
  v.segment<3>(12) = Vec3(0.0, 2.0, 0.0);
  Eigen::VectorXd without(24);
  Model plain;
  plain.AddTaperedBeam(beam);
  const Assembly plain_assembly(plain);
  EXPECT_NEAR(assembly.KineticEnergy(v) - plain_assembly.KineticEnergy(v), 0.5 * 0.7 * 4.0, kRoundoff);
  Eigen::VectorXd Q(24);
  ASSERT_TRUE(assembly.CalcExternalForces({}, model.reference(), Q));
  EXPECT_NEAR(Q.segment<3>(0).z() + Q.segment<3>(12).z(), -10.0 * (beam_mass + 0.7), 1e-12);
  Model bad;
  bad.AddTaperedBeam(beam);
  bad.AddPointMass(1, -1.0);
  EXPECT_THROW(bad.Validate(), InvalidParameter);
}

TEST(RigidBody, RigidityPassesGenericChecks) {
  RigidBodySpec spec = Box(1.5, 0.3, 0.2, 0.4);
  const std::unique_ptr<Constraint> rigidity = MakeRigidity(spec, 1);
  EXPECT_FALSE(rigidity->is_linear());
  EXPECT_EQ(rigidity->size(), 6);
  std::mt19937 rng(6);
  test::ConstraintCase k;
  // Consistent: node 1's frame turned (orthonormal), spinning with w.
  k.q_consistent = test::RandomCoordinates(rng);
  const Mat3 R = test::Rotation(0.9, Vec3(1.0, -0.5, 0.3));
  for (int a = 0; a < 3; ++a) k.q_consistent.segment<3>(NodeDof(1, kSlopeX + 3 * a)) = R.col(a);
  k.q_inconsistent = k.q_consistent;
  k.q_inconsistent.segment<3>(NodeDof(1, kSlopeY)) *= 1.2;
  k.v_consistent = test::RandomCoordinates(rng);
  const Vec3 w(0.4, 1.1, -0.8);
  for (int a = 0; a < 3; ++a) k.v_consistent.segment<3>(NodeDof(1, kSlopeX + 3 * a)) = w.cross(R.col(a));
  test::CheckConstraint(*rigidity, k);
}

TEST(RigidBody, BadSpecsNameTheirKey) {
  const auto message_of = [](auto edit) {
    RigidBodySpec spec = Box(1.0, 0.3, 0.2, 0.1);
    spec.name = "crank";
    edit(spec);
    try {
      Validate(spec);
    } catch (const InvalidParameter& e) {
      return e.key() + ": " + e.what();
    }
    return std::string();
  };
  EXPECT_EQ(message_of([](RigidBodySpec& s) { s.mass = 0.0; }), "mass: rigid body 'crank' mass = 0 kg: must be > 0");
  EXPECT_EQ(message_of([](RigidBodySpec& s) { s.inertia(2, 2) = -1.0; }),
            "inertia: rigid body 'crank' inertia Izz = -1 kg m^2: must be > 0");
  EXPECT_EQ(message_of([](RigidBodySpec& s) { s.inertia.diagonal() << 1.0, 2.0, 3.0; }),
            "inertia: rigid body 'crank' inertia Izz = 3 kg m^2: must be < Ixx + Iyy = 3 kg m^2 (triangle "
            "inequality of the principal moments)");
  // Principal moments 0.1, 1 and 3.9 (the last digits are the eigensolver's).
  const std::string principal =
      message_of([](RigidBodySpec& s) { s.inertia << 2.0, -1.9, 0.0, -1.9, 2.0, 0.0, 0.0, 0.0, 1.0; });
  EXPECT_EQ(principal.rfind("inertia: rigid body 'crank' inertia: the largest principal moment 3.", 0), 0u)
      << principal;
  EXPECT_NE(principal.find("kg m^2 (triangle inequality)"), std::string::npos) << principal;
  EXPECT_EQ(message_of([](RigidBodySpec& s) { s.inertia(0, 1) = 0.01; }),
            "inertia: rigid body 'crank' inertia: must be symmetric");
  EXPECT_EQ(message_of([](RigidBodySpec& s) { s.y_axis = Vec3(2.0, 0.0, 0.0); }),
            "y_axis: rigid body 'crank' y_axis = (2,0,0) is parallel to x_axis = (1,0,0): must not be");
  EXPECT_EQ(message_of([](RigidBodySpec& s) { s.position.x() = std::nan(""); }),
            "position: rigid body 'crank' position = (nan,0,0) m: must be finite");
}

}  // namespace
}  // namespace ancf
