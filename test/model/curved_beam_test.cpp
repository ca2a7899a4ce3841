// Curved beams: an arc's reference geometry (nodes on the circle, unit tangents, the section
// frame turned with the tangent), its stress-free reference for every taper variant and both
// formulations, a quarter circle under a tip load against Castigliano's closed form, and the
// arc's bad parameters.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "constraints/clamp.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/base/errors.hpp"
#include "engine/model/dofs.hpp"
#include "engine/model/kinematics.hpp"
#include "engine/model/model.hpp"
#include "engine/statics/statics.hpp"

namespace ancf {
namespace {

constexpr double kPi = std::numbers::pi;

// A quarter circle of radius R about the origin in the x-y plane, from (R, 0, 0) with its
// tangent along +y, the section's y axis towards the centre.
TaperedBeamSpec QuarterCircle(double R, int elements, const Section& section) {
  TaperedBeamSpec spec;
  spec.name = "arc";
  spec.start = Vec3(R, 0.0, 0.0);
  spec.axis = Vec3::UnitY();
  spec.y_axis = -Vec3::UnitX();
  spec.shape.kind = BeamShape::Kind::kArc;
  spec.shape.radius = R;
  spec.shape.angle = 0.5 * kPi;
  spec.shape.normal = Vec3::UnitZ();
  spec.elements = elements;
  spec.section = section;
  spec.material = {2.1e11, 0.3, 7850.0, 0.0};
  return spec;
}

TEST(CurvedBeam, ArcNodesLieOnTheCircleWithTheFrameTurningAlong) {
  Model model;
  model.AddTaperedBeam(QuarterCircle(2.0, 6, {0.02, 0.02, 0.02, 0.02}));
  const Body& body = model.bodies().front();
  EXPECT_NEAR(body.spec.length, kPi, 1e-15);  // R angle
  for (std::size_t i = 0; i < body.nodes.size(); ++i) {
    const double phi = 0.5 * kPi * static_cast<double>(i) / 6.0;
    const Vec12 q = model.node_reference(body.nodes[i]);
    EXPECT_LE((q.segment<3>(kPosition) - 2.0 * Vec3(std::cos(phi), std::sin(phi), 0.0)).norm(), 1e-15);
    EXPECT_LE((q.segment<3>(kSlopeX) - Vec3(-std::sin(phi), std::cos(phi), 0.0)).norm(), 1e-15);
    EXPECT_LE((q.segment<3>(kSlopeY) + Vec3(std::cos(phi), std::sin(phi), 0.0)).norm(), 1e-15);
    EXPECT_LE((q.segment<3>(kSlopeZ) - Vec3::UnitZ()).norm(), 1e-15);
  }
  // The elements' parametric length is the arc length, not the chord.
  EXPECT_NEAR(model.elements().front().element.length(), kPi / 6.0, 1e-15);
}

TEST(CurvedBeam, UnloadedArcIsStressFreeForEveryTaperAndFormulation) {
  // Internal force and strain energy vanish in the reference to round-off of E A (the forces'
  // scale) and of E A L (the energy's).
  const Section tapered{0.01, 0.03, 0.02, 0.01};
  for (Taper taper : {Taper::kI, Taper::kII, Taper::kIIConsistent}) {
    for (Formulation formulation : {Formulation::kContinuum, Formulation::kEnhanced}) {
      SCOPED_TRACE(std::string(ToString(taper)) + " " + std::string(ToString(formulation)));
      TaperedBeamSpec spec = QuarterCircle(1.0, 8, tapered);
      spec.taper = taper;
      spec.formulation = formulation;
      Model model;
      model.AddTaperedBeam(spec);
      const Assembly assembly(model);
      Eigen::VectorXd Q(assembly.num_q());
      const Eigen::VectorXd v = Eigen::VectorXd::Zero(assembly.num_q());
      ASSERT_TRUE(assembly.CalcForces({}, model.reference(), v, Q));
      const double EA = spec.material.E * 0.03 * 0.02;
      EXPECT_LE(Q.cwiseAbs().maxCoeff(), 1e-12 * EA);
      EXPECT_LE(std::abs(assembly.StrainEnergy(model.reference())), 1e-24 * EA * spec.length);
    }
  }
}

TEST(CurvedBeam, QuarterCircleUnderATipLoadFollowsCastigliano) {
  // Clamped at (R, 0, 0), a force P along +y at the free end (0, R, 0): bending and stretching
  // give delta_y = P R^3 pi / (4 E I) + P R pi / (4 E A) (shear adds 2e-5 of that here). P makes
  // delta / R = 1e-4, so the geometric nonlinearity is of that order too. Curved elements lock
  // (membrane locking: the cubic interpolation couples bending to stretching): the error is
  // -6.7e-2 at 16 elements, -4.2e-3 at 32, -2.1e-4 at 64 and +3e-5 (the neglected shear) at 128.
  constexpr double R = 1.0, h = 0.01;
  for (Formulation formulation : {Formulation::kContinuum, Formulation::kEnhanced}) {
    SCOPED_TRACE(std::string(ToString(formulation)));
    TaperedBeamSpec spec = QuarterCircle(R, 128, {h, h, h, h});
    spec.material.nu = 0.0;
    spec.formulation = formulation;
    const double E = spec.material.E, I = std::pow(h, 4) / 12.0, A = h * h;
    const double P = 1e-4 * R * 4.0 * E * I / (kPi * R * R * R);
    Model model;
    model.AddTaperedBeam(spec);
    const Body& body = model.bodies().front();
    model.AddConstraint(MakeClamp(body.nodes.front(), model.node_reference(body.nodes.front())));
    model.AddNodalForce({body.nodes.back(), Vec3(0.0, P, 0.0), {}});
    const Assembly assembly(model);
    const StaticResult r = SolveStatics(assembly);
    ASSERT_TRUE(r.report.ok()) << r.report.message;
    const Vec3 u = NodePosition(r.q, body.nodes.back()) - NodePosition(model.reference(), body.nodes.back());
    const double expected = P * R * R * R * kPi / (4.0 * E * I) + P * R * kPi / (4.0 * E * A);
    EXPECT_NEAR(u.y(), expected, 1e-4 * expected);
    // The other in-plane component: delta_x = P R^3 / (2 E I) from M dM/dFx.
    EXPECT_NEAR(u.x(), P * R * R * R / (2.0 * E * I), 1e-4 * expected);
    EXPECT_NEAR(u.z(), 0.0, 1e-12);
  }
}

TEST(CurvedBeam, BadArcsNameTheirKey) {
  const auto key_of = [](TaperedBeamSpec spec) {
    try {
      Model model;
      model.AddTaperedBeam(spec);
    } catch (const InvalidParameter& e) {
      return e.key();
    }
    return std::string("(none)");
  };
  TaperedBeamSpec spec = QuarterCircle(1.0, 4, {0.01, 0.01, 0.01, 0.01});
  spec.shape.radius = 0.0;
  EXPECT_EQ(key_of(spec), "shape.radius");
  spec = QuarterCircle(1.0, 4, {0.01, 0.01, 0.01, 0.01});
  spec.shape.angle = 7.0;
  EXPECT_EQ(key_of(spec), "shape.angle");
  spec = QuarterCircle(1.0, 4, {0.01, 0.01, 0.01, 0.01});
  spec.shape.normal = Vec3(0.0, 1.0, 1.0);
  EXPECT_EQ(key_of(spec), "shape.normal");
  spec = QuarterCircle(0.004, 4, {0.01, 0.01, 0.01, 0.01});
  EXPECT_EQ(key_of(spec), "shape.radius");  // smaller than the section
}

}  // namespace
}  // namespace ancf
