// Curved beams: an arc's reference geometry (nodes on the circle, unit tangents, the section
// frame turned with the tangent), its stress-free reference for every taper variant and both
// formulations, a quarter circle under a tip load against Castigliano's closed form, a free
// ring's in-plane modes against the thin-ring closed form, both integrators on a swinging
// quarter circle, curves through points (a circle through its points, a helix whose energy a
// rigid rotation leaves unchanged, loaded or not), and the shapes' bad parameters.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "constraints/clamp.hpp"
#include "engine/analysis/analysis.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/base/errors.hpp"
#include "engine/io/model_file.hpp"
#include "engine/modal/modal.hpp"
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

// The key of the InvalidParameter that building spec throws, "(none)" when it builds.
std::string KeyOf(const TaperedBeamSpec& spec) {
  try {
    Model model;
    model.AddTaperedBeam(spec);
  } catch (const InvalidParameter& e) {
    return e.key();
  }
  return "(none)";
}

TEST(CurvedBeam, BadArcsNameTheirKey) {
  TaperedBeamSpec spec = QuarterCircle(1.0, 4, {0.01, 0.01, 0.01, 0.01});
  spec.shape.radius = 0.0;
  EXPECT_EQ(KeyOf(spec), "shape.radius");
  spec = QuarterCircle(1.0, 4, {0.01, 0.01, 0.01, 0.01});
  spec.shape.angle = 7.0;
  EXPECT_EQ(KeyOf(spec), "shape.angle");
  spec = QuarterCircle(1.0, 4, {0.01, 0.01, 0.01, 0.01});
  spec.shape.normal = Vec3(0.0, 1.0, 1.0);
  EXPECT_EQ(KeyOf(spec), "shape.normal");
  spec = QuarterCircle(0.004, 4, {0.01, 0.01, 0.01, 0.01});
  EXPECT_EQ(KeyOf(spec), "shape.radius");  // smaller than the section
  // A closed ring: at least 3 elements, and no taper (its ends meet at one node).
  spec = QuarterCircle(1.0, 2, {0.01, 0.01, 0.01, 0.01});
  spec.shape.angle = 2.0 * kPi;
  EXPECT_EQ(KeyOf(spec), "elements");
  spec = QuarterCircle(1.0, 8, {0.01, 0.02, 0.01, 0.01});
  spec.shape.angle = 2.0 * kPi;
  EXPECT_EQ(KeyOf(spec), "section");
}

TEST(CurvedBeam, FreeRingInPlaneModesFollowTheThinRingClosedForm) {
  // A closed ring (an arc of 2 pi: its last element ends at its first node), free: 6 rigid modes,
  // then in pairs (cos n theta, sin n theta) the inextensional in-plane bending modes
  // omega_n = n (n^2 - 1) / sqrt(n^2 + 1) sqrt(E I / (rho A R^4)), I = b a^3 / 12 about the
  // ring's normal. The section is 3 times deeper out of the plane, so the out-of-plane modes lie
  // apart. The closed form neglects shear, rotary inertia and stretching, which lower omega_n
  // as (a / R)^2 (measured -8e-5, -1.2e-4, -1.6e-4 for n = 2, 3, 4 at R / a = 100); curved
  // elements lock (membrane locking), which raises it. At R / a = 200 and 512 elements the
  // errors are +2.7e-5, +4.2e-5, +6.2e-5 (continuum; enhanced alike), inside 1e-4.
  constexpr double R = 1.0, a = 0.005, b = 0.015;
  for (Formulation formulation : {Formulation::kContinuum, Formulation::kEnhanced}) {
    SCOPED_TRACE(std::string(ToString(formulation)));
    TaperedBeamSpec spec = QuarterCircle(R, 512, {a, a, b, b});
    spec.shape.angle = 2.0 * kPi;
    spec.material.nu = 0.0;
    spec.formulation = formulation;
    Model model;
    model.AddTaperedBeam(spec);
    const Body& body = model.bodies().front();
    ASSERT_TRUE(body.closed);
    ASSERT_EQ(body.nodes.size(), 512u);  // one node per element: the ring closes on node 0
    const Assembly assembly(model);
    ModalSettings settings;
    settings.modes = 14;
    const ModalResult result = ComputeModes(assembly, model.reference(), Eigen::VectorXd(), settings);
    ASSERT_TRUE(result.report.ok()) << result.report.message;
    int rigid = 0;
    std::vector<double> in_plane;
    for (const Mode& mode : result.modes) {
      if (mode.kind == ModeKind::kRigid) {
        ++rigid;
        continue;
      }
      // In the plane: no motion along the normal z.
      double out = 0.0, all = mode.shape.squaredNorm();
      for (int node : body.nodes) out += std::pow(mode.shape(NodeDof(node, kPosition) + 2), 2);
      if (out < 1e-4 * all) in_plane.push_back(mode.omega_rad_s);
    }
    EXPECT_EQ(rigid, 6);
    ASSERT_GE(in_plane.size(), 6u);
    const double E = spec.material.E, I = b * a * a * a / 12.0, rhoA = spec.material.rho * a * b;
    for (int n = 2; n <= 4; ++n) {
      const double expected = n * (n * n - 1) / std::sqrt(n * n + 1.0) * std::sqrt(E * I / (rhoA * std::pow(R, 4)));
      for (int k = 0; k < 2; ++k) {
        EXPECT_NEAR(in_plane[static_cast<std::size_t>(2 * (n - 2) + k)], expected, 1e-4 * expected) << "n = " << n;
      }
    }
  }
}

// A curve through points of a helix of radius r and rise c per radian about z, from angle 0 to
// phi_end, with its exact unit tangents; rotation turns the points and tangents (and the start
// y axis, the radial direction inwards).
TaperedBeamSpec Helix(int elements, double phi_end, const Mat3& rotation = Mat3::Identity()) {
  constexpr double r = 1.0, c = 0.2;
  TaperedBeamSpec spec;
  spec.name = "helix";
  spec.shape.kind = BeamShape::Kind::kNodes;
  for (int i = 0; i <= elements; ++i) {
    const double phi = phi_end * i / elements;
    spec.shape.positions.push_back(rotation * Vec3(r * std::cos(phi), r * std::sin(phi), c * phi));
    spec.shape.tangents.push_back(rotation * Vec3(-r * std::sin(phi), r * std::cos(phi), c).normalized());
  }
  spec.y_axis = rotation * -Vec3::UnitX();
  spec.elements = elements;
  spec.section = {0.02, 0.02, 0.02, 0.02};
  spec.material = {2.1e11, 0.3, 7850.0, 0.0};
  return spec;
}

// q with every node's position and gradients turned by rotation.
Eigen::VectorXd Rotated(const Eigen::VectorXd& q, const Mat3& rotation) {
  Eigen::VectorXd out = q;
  for (Eigen::Index k = 0; k < q.size(); k += 3) out.segment<3>(k) = rotation * q.segment<3>(k);
  return out;
}

TEST(CurvedBeam, CurveThroughPointsOfACircleIsTheArc) {
  // With the circle's tangents the curve's nodes and frames are the arc's; from the spline the
  // interior tangents are exact too (a parabola through three equally spaced points of a circle
  // has the chord of its neighbours as its middle tangent), and the frame carried along a plane
  // curve keeps z on the plane's normal.
  const TaperedBeamSpec arc = QuarterCircle(2.0, 6, {0.02, 0.02, 0.02, 0.02});
  Model reference;
  reference.AddTaperedBeam(arc);
  for (bool spline : {false, true}) {
    SCOPED_TRACE(spline ? "spline tangents" : "given tangents");
    TaperedBeamSpec spec = arc;
    spec.shape = {};
    spec.shape.kind = BeamShape::Kind::kNodes;
    for (int node : reference.bodies().front().nodes) {
      const Vec12 q = reference.node_reference(node);
      spec.shape.positions.push_back(q.segment<3>(kPosition));
      if (!spline) spec.shape.tangents.push_back(q.segment<3>(kSlopeX));
    }
    Model model;
    model.AddTaperedBeam(spec);
    const Body& body = model.bodies().front();
    EXPECT_LE((body.spec.start - arc.start).norm(), 1e-15);
    // The Hermite pieces' own arc length approximates the circle's to O(angle^4) per piece
    // (measured 6.5e-6 relative at pi / 12 with the circle's tangents; 3.8e-5 with the spline's,
    // whose end tangents, from the end parabolas, are of second order).
    EXPECT_NEAR(body.spec.length, arc.shape.radius * arc.shape.angle, (spline ? 1e-4 : 1e-5) * kPi);
    for (std::size_t i = 0; i < body.nodes.size(); ++i) {
      const Vec12 expected = reference.node_reference(static_cast<int>(i));
      const Vec12 q = model.node_reference(body.nodes[i]);
      const bool exact = !spline || (i > 0 && i + 1 < body.nodes.size());
      EXPECT_LE((q.segment<3>(kPosition) - expected.segment<3>(kPosition)).norm(), 1e-14);
      if (exact) {
        EXPECT_LE((q.tail<9>() - expected.tail<9>()).norm(), 1e-13) << "node " << i;
      }
      EXPECT_LE((q.segment<3>(kSlopeZ) - Vec3::UnitZ()).norm(), 1e-14);
    }
    const Assembly assembly(model);
    Eigen::VectorXd Q(assembly.num_q());
    ASSERT_TRUE(assembly.CalcForces({}, model.reference(), Eigen::VectorXd::Zero(assembly.num_q()), Q));
    EXPECT_LE(Q.cwiseAbs().maxCoeff(), 1e-12 * arc.material.E * 0.02 * 0.02);
  }
}

TEST(CurvedBeam, HelixEnergyIsUnchangedByARigidRotation) {
  // The helix's reference is stress-free, and stays so when turned rigidly; loaded along its
  // axis, clamped at its start, it deforms into the same shape in every orientation: the
  // rotated problem's solution is the rotated solution, with the same strain energy, and
  // turning the loaded state rigidly changes neither its energy nor (but for the rotation) its
  // internal forces. Tolerances: round-off of E A (forces), E A L (energy) and the Newton
  // tolerance of the statics (positions, relative to the tip's displacement).
  const Mat3 rotation = Eigen::AngleAxisd(0.7, Vec3(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  const double EA = 2.1e11 * 0.02 * 0.02;
  StaticResult solved[2];
  double energy[2];
  for (int k = 0; k < 2; ++k) {
    const Mat3 turn = k == 0 ? Mat3::Identity() : rotation;
    Model free;
    free.AddTaperedBeam(Helix(24, 1.5 * kPi, turn));
    const Assembly unloaded(free);
    Model model;
    model.AddTaperedBeam(Helix(24, 1.5 * kPi, turn));
    const Body& body = model.bodies().front();
    Eigen::VectorXd Q(unloaded.num_q());
    const Eigen::VectorXd v = Eigen::VectorXd::Zero(unloaded.num_q());
    ASSERT_TRUE(unloaded.CalcForces({}, model.reference(), v, Q));
    EXPECT_LE(Q.cwiseAbs().maxCoeff(), 1e-12 * EA);
    const double length = body.spec.length;
    EXPECT_LE(std::abs(unloaded.StrainEnergy(model.reference())), 1e-24 * EA * length);
    const Eigen::VectorXd turned = Rotated(model.reference(), rotation);
    EXPECT_LE(std::abs(unloaded.StrainEnergy(turned)), 1e-22 * EA * length);
    model.AddConstraint(MakeClamp(body.nodes.front(), model.node_reference(body.nodes.front())));
    model.AddNodalForce({body.nodes.back(), turn * Vec3(0.0, 0.0, 2e4), {}});
    const Assembly assembly(model);
    solved[k] = SolveStatics(assembly);
    ASSERT_TRUE(solved[k].report.ok()) << solved[k].report.message;
    energy[k] = assembly.StrainEnergy(solved[k].q);
    if (k == 0) {
      // The loaded state turned rigidly: the same energy, the internal forces turned.
      Eigen::VectorXd Q0(assembly.num_q()), Q1(assembly.num_q());
      ASSERT_TRUE(unloaded.CalcForces({}, solved[0].q, v, Q0));
      ASSERT_TRUE(unloaded.CalcForces({}, Rotated(solved[0].q, rotation), v, Q1));
      EXPECT_NEAR(unloaded.StrainEnergy(Rotated(solved[0].q, rotation)), energy[0], 1e-12 * energy[0]);
      EXPECT_LE((Q1 - Rotated(Q0, rotation)).cwiseAbs().maxCoeff(), 1e-9 * Q0.cwiseAbs().maxCoeff());
    }
  }
  EXPECT_GT(energy[0], 0.0);
  EXPECT_NEAR(energy[1], energy[0], 1e-8 * energy[0]);
  const Eigen::VectorXd expected = Rotated(solved[0].q, rotation);
  EXPECT_LE((solved[1].q - expected).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(CurvedBeam, BadCurvesNameTheirKey) {
  EXPECT_EQ(KeyOf(Helix(6, kPi)), "(none)");
  TaperedBeamSpec spec = Helix(6, kPi);
  spec.shape.positions[3] = spec.shape.positions[2];
  EXPECT_EQ(KeyOf(spec), "shape.positions[3]");  // coincident points
  spec = Helix(6, kPi);
  spec.shape.tangents[4] *= -1.0;
  EXPECT_EQ(KeyOf(spec), "shape.tangents[4]");  // a tangent that reverses
  spec = Helix(6, kPi);
  spec.shape.tangents.pop_back();
  EXPECT_EQ(KeyOf(spec), "shape.tangents");  // not one per point
  spec = Helix(6, kPi);
  spec.shape.tangents.clear();
  spec.shape.positions[3] = spec.shape.positions[1];  // the spline through them turns back
  spec.shape.positions[3].z() += 1e-3;
  EXPECT_EQ(KeyOf(spec), "shape.positions[2]");
  spec = Helix(6, kPi);
  spec.elements = 5;
  EXPECT_EQ(KeyOf(spec), "elements");
  spec = Helix(6, kPi);
  spec.section = {0.9, 0.9, 2.2, 2.2};  // deeper than the curvature radius 1.04 allows
  EXPECT_EQ(KeyOf(spec), "shape");
  spec = Helix(6, kPi);
  spec.shape.y_axes.assign(7, Vec3::UnitX());
  spec.shape.y_axes[0] = spec.shape.tangents[0];
  EXPECT_EQ(KeyOf(spec), "shape.y_axes[0]");
  spec = Helix(6, kPi);
  spec.y_axis = spec.shape.tangents[0];
  EXPECT_EQ(KeyOf(spec), "y_axis");
}

TEST(CurvedBeam, QuarterCircleSwingsAlikeWithBothIntegratorsAndKeepsItsEnergy) {
  // Every analysis works on curved bodies: the clamped quarter circle (R = 1 m, 20 mm square,
  // 16 enhanced elements) released from rest under gravity out of its plane. Without damping
  // IDA keeps the total energy to 1e-5 of the largest kinetic energy (rtol 1e-8; measured
  // 5.6e-7), and HHT (alpha = -0.05, dt = 0.1 ms) follows IDA's tip within 1e-3 of its 12 mm
  // swing after 0.1 s (measured 8.5e-5).
  const std::string text = R"({"version": 2,
    "materials": [{"name": "steel", "E": 2.1e11, "nu": 0.3, "rho": 7850}],
    "bodies": [{"name": "arc", "material": "steel", "start": [1, 0, 0], "axis": [0, 1, 0], "y_axis": [-1, 0, 0],
                "shape": {"type": "arc", "radius": 1, "angle": 1.5707963267948966, "normal": [0, 0, 1]},
                "elements": 16, "formulation": "enhanced",
                "section": {"a0": 0.02, "a1": 0.02, "b0": 0.02, "b1": 0.02}}],
    "joints": [{"type": "clamp", "node": "arc:start"}],
    "loads": [{"type": "gravity", "g": [0, 0, -9.81]}],
    "analysis": ANALYSIS})";
  const auto run = [&](const std::string& analysis) {
    std::string t = text;
    t.replace(t.find("ANALYSIS"), 8, analysis);
    const ModelFile file = ReadModelFileText(t);
    BuiltModel built = BuildModel(file);
    const Assembly assembly(built.model);
    const AnalysisResult result = RunAnalysis(assembly, file.analysis);
    EXPECT_TRUE(result.report().ok()) << result.report().message;
    return std::make_pair(std::move(built), result.trajectory);
  };
  const auto [ida_model, ida] =
      run(R"({"type": "dynamic", "integrator": "ida", "t_end": 0.1, "output_dt": 0.005, "rtol": 1e-8})");
  const auto [hht_model, hht] =
      run(R"({"type": "dynamic", "integrator": "hht", "alpha": -0.05, "t_end": 0.1, "output_dt": 0.005, "dt": 1e-4})");
  ASSERT_FALSE(ida.samples.empty());
  ASSERT_FALSE(hht.samples.empty());
  double kinetic = 0.0, drift = 0.0;
  for (const Sample& s : ida.samples) {
    kinetic = std::max(kinetic, s.kinetic);
    drift = std::max(drift, std::abs(s.total - ida.samples.front().total));
  }
  EXPECT_GT(kinetic, 0.0);
  EXPECT_LE(drift, 1e-5 * kinetic);
  const int tip = ida_model.model.bodies().front().nodes.back();
  const Vec3 a = NodePosition(ida.samples.back().q, tip), b = NodePosition(hht.samples.back().q, tip);
  const double swing = std::abs(a.z());
  EXPECT_GT(swing, 0.005);
  EXPECT_LE((a - b).norm(), 1e-3 * swing);
}

}  // namespace
}  // namespace ancf
