// Multibody models against closed forms: the compound pendulum's period at small and large
// amplitude and its pivot reaction, the spring-damper oscillator's period and logarithmic
// decrement, the spinning hub's drive, a point mass and a welded rigid body at a cantilever's tip
// against the frequency equation of a beam with a tip mass and rotary inertia, the welded
// body's weight against a tip force, and a beam welded to a rigid body as stiff as a clamped one
// on every mesh. The multibody examples in examples/ are the models.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "constraints/all.hpp"
#include "constraints/joints.hpp"
#include "engine/analysis/analysis.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/io/model_file.hpp"
#include "engine/io/model_kinds.hpp"
#include "engine/model/dofs.hpp"
#include "engine/model/kinematics.hpp"

namespace ancf {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.81;

std::string Example(const std::string& name) { return std::string(ANCFDAE_SOURCE_DIR) + "/examples/" + name; }

// A model file run as `ancfdae run` runs it: built, its initial velocities, its analysis.
struct Run {
  ModelFile file;
  BuiltModel built;
  std::unique_ptr<Assembly> assembly;
  AnalysisResult result;
};
std::unique_ptr<Run> RunFile(ModelFile file) {
  auto run = std::make_unique<Run>();
  run->file = std::move(file);
  run->built = BuildModel(run->file);
  run->assembly = std::make_unique<Assembly>(run->built.model);
  Analysis a = run->file.analysis;
  if (run->built.moving) a.dynamic.v0 = run->built.v0;
  run->result = RunAnalysis(*run->assembly, a);
  EXPECT_TRUE(run->result.report().ok()) << run->result.report().message;
  return run;
}

// Times where f(sample) changes sign (linear interpolation between samples), after t_min.
template <class F>
std::vector<double> Crossings(const Trajectory& traj, F f, double t_min = 0.0) {
  std::vector<double> times;
  for (std::size_t k = 1; k < traj.samples.size(); ++k) {
    const double a = f(traj.samples[k - 1]), b = f(traj.samples[k]);
    if (traj.samples[k].t <= t_min || !(a * b < 0.0)) continue;
    const double ta = traj.samples[k - 1].t, tb = traj.samples[k].t;
    times.push_back(ta + (tb - ta) * a / (a - b));
  }
  return times;
}

// Complete elliptic integral of the first kind K(k) by the arithmetic-geometric mean.
double EllipticK(double k) {
  double a = 1.0, b = std::sqrt(1.0 - k * k);
  for (int i = 0; i < 30; ++i) {
    const double m = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = m;
  }
  return kPi / (2.0 * a);
}

// The compound pendulum of examples/compound_pendulum.json: m = 2 kg, the centre d = 0.5 m from
// the pivot, I about the pivot = Izz + m d^2.
constexpr double kBarMass = 2.0, kBarOffset = 0.5, kBarIzz = 0.16673;
const double kPivotInertia = kBarIzz + kBarMass * kBarOffset * kBarOffset;
const double kOmega0 = std::sqrt(kBarMass * kG * kBarOffset / kPivotInertia);
// The period from crossings 1e-3 s apart by linear interpolation, and IDA at rtol 1e-9: the
// interpolation's error dt^2 |f''| / (8 |f'|) ~ 1e-6 s.
constexpr double kPeriodTolerance = 1e-5;

TEST(CompoundPendulum, LargeAmplitudePeriodIsTheEllipticIntegral) {
  // Released horizontal: amplitude pi/2, T = 4 K(sin(pi/4)) / omega0. The centre's vertical
  // velocity d cos(theta) theta' changes sign at the bottom (T/4) and at the far extreme (T/2).
  const auto run = RunFile(LoadModelFile(Example("compound_pendulum.json")));
  const Trajectory& traj = run->result.trajectory;
  const double expected = 4.0 * EllipticK(std::sin(kPi / 4.0)) / kOmega0;
  const std::vector<double> quarters = Crossings(
      traj, [](const Sample& s) { return s.v(1); }, 0.1);
  ASSERT_GE(quarters.size(), 2u);
  EXPECT_NEAR(4.0 * quarters[0], expected, kPeriodTolerance * expected);
  EXPECT_NEAR(2.0 * quarters[1], expected, kPeriodTolerance * expected);
  // Energy: conserved to IDA's accumulated error over ~1e4 steps at rtol 1e-9.
  const double mgd = kBarMass * kG * kBarOffset;
  for (const Sample& s : traj.samples) EXPECT_NEAR(s.total, 0.0, 1e-5 * mgd);
}

TEST(CompoundPendulum, PivotReactionIsMassTimesCentreAccelerationMinusWeight) {
  // R = m (a_G - g), a_G = alpha z x r - omega^2 r with r the centre from the pivot, omega = (r x
  // v)_z / d^2 and alpha = (r x m g)_z / I; the reaction probe gives R and no moment.
  const auto run = RunFile(LoadModelFile(Example("compound_pendulum.json")));
  const Vec3 g(0.0, -kG, 0.0);
  const int probe = 3;  // pivot_reaction
  ASSERT_EQ(run->file.outputs.probes[probe].kind, "reaction");
  double worst = 0.0;
  for (std::size_t k = 0; k < run->result.trajectory.samples.size(); k += 50) {
    const Sample& s = run->result.trajectory.samples[k];
    const Vec3 r = s.q.head<3>(), v = s.v.head<3>();
    const double omega = r.cross(v).z() / r.squaredNorm();
    const double alpha = r.cross(kBarMass * g).z() / kPivotInertia;
    const Vec3 a_G = alpha * Vec3::UnitZ().cross(r) - omega * omega * r;
    const Vec3 expected = kBarMass * (a_G - g);
    const ProbeSnapshot snapshot{s.t, &s.q, &s.v, &s.lambda, {s.t, 1.0}, s.kinetic};
    const std::vector<double> values = ProbeValues(run->file, {run->built, *run->assembly, probe}, snapshot);
    ASSERT_EQ(values.size(), 6u);
    worst = std::max(worst, (Vec3(values[0], values[1], values[2]) - expected).norm());
    EXPECT_LE(Vec3(values[3], values[4], values[5]).norm(), 1e-9 * kBarMass * kG * kBarOffset);
  }
  // The multipliers are algebraic variables outside IDA's error test (suppressed), interpolated
  // at the output times: measured 4e-6 relative to the weight.
  EXPECT_LE(worst, 1e-5 * kBarMass * kG);
}

TEST(CompoundPendulum, SmallAmplitudePeriodIsTwoPiOverOmega0) {
  // Hanging down, started with theta' = theta0 omega0 (the rigid field about the pivot, so the
  // start is consistent): T = 2 pi / omega0 (1 + theta0^2 / 16 + O(theta0^4)). The amplitude
  // 0.02 rad keeps the motion well above IDA's absolute tolerance (a motion near atol is
  // integrated with a relative error far above rtol).
  ModelFile file = LoadModelFile(Example("compound_pendulum.json"));
  BodyEntry& bar = file.bodies[0];
  bar.rigid.position = Vec3(0.0, -kBarOffset, 0.0);
  bar.rigid.x_axis = Vec3(0.0, -1.0, 0.0);
  bar.rigid.y_axis = Vec3(1.0, 0.0, 0.0);
  const double theta0 = 0.02;
  bar.angular_velocity = Vec3(0.0, 0.0, theta0 * kOmega0);
  bar.velocity = Vec3(theta0 * kOmega0 * kBarOffset, 0.0, 0.0);
  const auto run = RunFile(file);
  const std::vector<double> zeros = Crossings(
      run->result.trajectory, [](const Sample& s) { return s.q(0); }, 0.1);
  ASSERT_GE(zeros.size(), 2u);
  const double expected = 2.0 * kPi / kOmega0 * (1.0 + theta0 * theta0 / 16.0);
  EXPECT_NEAR(2.0 * zeros[0], expected, kPeriodTolerance * expected);
  EXPECT_NEAR(zeros[1], expected, kPeriodTolerance * expected);
}

TEST(CompoundPendulum, SphericalJointSwingsAsTheRevolute) {
  // Released horizontal in the x-y plane under gravity -y, a spherical pivot leaves the motion
  // planar: the same period as the revolute's.
  ModelFile file = LoadModelFile(Example("compound_pendulum.json"));
  file.joints[0].kind = "spherical";
  file.outputs.probes.erase(file.outputs.probes.begin());  // the angle probe needs a revolute
  const auto run = RunFile(file);
  const double expected = 4.0 * EllipticK(std::sin(kPi / 4.0)) / kOmega0;
  const std::vector<double> quarters = Crossings(
      run->result.trajectory, [](const Sample& s) { return s.v(1); }, 0.1);
  ASSERT_GE(quarters.size(), 2u);
  EXPECT_NEAR(2.0 * quarters[1], expected, kPeriodTolerance * expected);
  for (const Sample& s : run->result.trajectory.samples) EXPECT_NEAR(s.q(2), 0.0, 1e-9);
}

TEST(DistanceJoint, CentreSwingsAsASimplePendulumAndTheBarDoesNotTurn) {
  // A distance joint holds only the centre at 0.5 m from the pivot: the centre is a simple
  // pendulum (T = 4 K(sin 45 deg) sqrt(l / g) from horizontal) and no torque turns the bar.
  ModelFile file = LoadModelFile(Example("compound_pendulum.json"));
  JointEntry& joint = file.joints[0];
  joint.kind = "distance";
  joint.point = Vec3::Zero();  // on the ground; the node's own point is the centre
  file.outputs.probes.erase(file.outputs.probes.begin());
  const auto run = RunFile(file);
  const double expected = 4.0 * EllipticK(std::sin(kPi / 4.0)) * std::sqrt(kBarOffset / kG);
  const std::vector<double> quarters = Crossings(
      run->result.trajectory, [](const Sample& s) { return s.v(1); }, 0.1);
  ASSERT_GE(quarters.size(), 2u);
  EXPECT_NEAR(2.0 * quarters[1], expected, kPeriodTolerance * expected);
  for (const Sample& s : run->result.trajectory.samples) {
    EXPECT_NEAR(s.q.head<3>().norm(), kBarOffset, 1e-8);
    EXPECT_NEAR(s.q(kSlopeX), 1.0, 1e-8);  // the bar's x axis stays along +x
  }
}

// A rigid block (2 kg, Izz 0.03 kg m^2) without gravity, on one joint to the ground at its
// centre, as model-file text with the joint and loads given.
ModelFile Block(const std::string& joint, const std::string& loads, const std::string& velocities) {
  return ReadModelFileText(R"({"version": 2,
    "bodies": [{"name": "block", "type": "rigid", "mass": 2, "inertia": [0.02, 0.025, 0.03, 0, 0, 0])" +
                           (velocities.empty() ? "" : ", " + velocities) + R"(}],
    "joints": [)" + joint + R"(], "loads": [)" +
                           loads + R"(],
    "analysis": {"type": "dynamic", "integrator": "ida", "t_end": 2, "output_dt": 0.001, "rtol": 1e-9}})");
}

TEST(CylindricalJoint, BlockSlidesAndTurnsFreelyAlongTheAxis) {
  // Started with 0.3 m/s along x and 2 rad/s about x (and a velocity across the axis, which the
  // start's projection removes): x = 0.3 t and the angle about x is 2 t, up to IDA's phase
  // error, which grows by about rtol per step (2.4e-6 rad after 2 s, 4 rad).
  const auto run = RunFile(Block(R"({"type": "cylindrical", "name": "sleeve", "node": "block", "axis": [1, 0, 0]})", "",
                                 R"("velocity": [0.3, 0.1, 0], "angular_velocity": [2, 0, 0])"));
  EXPECT_NEAR(run->result.trajectory.start.velocity_change, 0.1, 1e-12);
  for (const Sample& s : run->result.trajectory.samples) {
    EXPECT_NEAR(s.q(0), 0.3 * s.t, 1e-8) << s.t;
    const Vec3 v_axis = s.q.segment<3>(kSlopeY);
    EXPECT_NEAR(std::remainder(std::atan2(v_axis.z(), v_axis.y()) - 2.0 * s.t, 2.0 * kPi), 0.0, 1e-5) << s.t;
  }
}

TEST(RotationalSpringDamper, TorsionalOscillatorPeriodIsTwoPiSqrtIOverK) {
  // The block on a revolute about z with a rotational spring k = 3 N m/rad: T = 2 pi sqrt(Izz/k).
  const auto run = RunFile(Block(R"({"type": "revolute", "name": "hinge", "node": "block", "axis": [0, 0, 1]})",
                                 R"({"type": "rotational-spring-damper", "joint": "hinge", "stiffness": 3})",
                                 R"("angular_velocity": [0, 0, 0.5])"));
  const double expected = 2.0 * kPi * std::sqrt(0.03 / 3.0);
  const std::vector<double> zeros = Crossings(
      run->result.trajectory, [](const Sample& s) { return s.q(kSlopeX + 1); }, 0.01);
  ASSERT_GE(zeros.size(), 3u);
  EXPECT_NEAR(zeros[2] - zeros[0], expected, kPeriodTolerance * expected);
}

TEST(Torque, ConstantTorqueTurnsTheBlockAtTOverI) {
  // T = 0.06 N m about z on the block on a revolute: theta = T t^2 / (2 Izz) = t^2, up to IDA's
  // global error (BDF order <= 2 at rtol 1e-9: 1.3e-6 relative, 5e-8 at rtol 1e-11).
  const auto run = RunFile(Block(R"({"type": "revolute", "name": "hinge", "node": "block", "axis": [0, 0, 1]})",
                                 R"({"type": "torque", "node": "block", "axis": [0, 0, 1], "torque": 0.06})", ""));
  double previous = 0.0, turns = 0.0;
  for (const Sample& s : run->result.trajectory.samples) {
    const double wrapped = std::atan2(s.q(kSlopeX + 1), s.q(kSlopeX));
    if (wrapped - previous < -kPi) turns += 1.0;
    previous = wrapped;
    EXPECT_NEAR(wrapped + 2.0 * kPi * turns, s.t * s.t, 1e-5 * (1.0 + s.t * s.t)) << s.t;
  }
}

TEST(Assemble, AViolatedStartIsMovedToTheNearestConsistentConfiguration) {
  // A distance joint of 0.45 m on the 0.5 m pendulum: bad input without assemble; with it the
  // start moves by 0.05 m and the run goes on.
  ModelFile file = LoadModelFile(Example("compound_pendulum.json"));
  file.joints[0].kind = "distance";
  file.joints[0].point = Vec3::Zero();
  file.joints[0].length = 0.45;
  file.outputs.probes.erase(file.outputs.probes.begin());
  file.analysis.dynamic.t_end = 0.1;
  EXPECT_THROW(RunFile(file), std::invalid_argument);
  file.analysis.assemble = true;
  const auto run = RunFile(file);
  EXPECT_NEAR(run->result.trajectory.start.position_move, 0.05, 1e-9);
  EXPECT_NEAR(run->result.trajectory.samples.front().q.head<3>().norm(), 0.45, 1e-12);
}

TEST(UniversalJoint, CardanShaftFollowsTanPhi2EqualsTanPhi1CosBeta) {
  // Two rigid shafts meeting at the origin at beta = 30 deg, each on a revolute to the ground,
  // joined by a universal joint whose cross arms are z (on the input) and the output's in-plane
  // normal: with the input driven at phi1 = 3 t, a1 . a2 = 0 gives tan phi2 = tan phi1 cos beta.
  // The universal's spherical part repeats the revolutes' fixed points: three equations removed.
  const double beta = kPi / 6.0, c = std::cos(beta), s = std::sin(beta);
  const std::string d = "[" + std::to_string(c) + ", " + std::to_string(s) + ", 0]";
  const std::string normal = "[" + std::to_string(-s) + ", " + std::to_string(c) + ", 0]";
  const ModelFile file = ReadModelFileText(R"({"version": 2,
    "bodies": [
      {"name": "input", "type": "rigid", "mass": 1, "inertia": [0.002, 0.08, 0.08, 0, 0, 0], "position": [-0.5, 0, 0]},
      {"name": "output", "type": "rigid", "mass": 1, "inertia": [0.002, 0.08, 0.08, 0, 0, 0],
       "position": [)" + std::to_string(0.5 * c) +
                                           ", " + std::to_string(0.5 * s) + R"(, 0], "x_axis": )" + d +
                                           R"(, "y_axis": )" + normal + R"(}],
    "joints": [
      {"type": "revolute", "name": "in", "node": "input", "point": [0, 0, 0], "axis": [1, 0, 0],
       "angle": {"type": "expression", "f": "3 * t", "df": "3", "ddf": "0"}},
      {"type": "revolute", "name": "out", "node": "output", "point": [0, 0, 0], "axis": )" +
                                           d + R"(},
      {"type": "universal", "name": "cardan", "node": "output", "to": "input", "point": [0, 0, 0],
       "axis": )" + normal + R"(, "axis2": [0, 0, 1]}],
    "analysis": {"type": "dynamic", "integrator": "ida", "t_end": 2, "output_dt": 0.01, "rtol": 1e-10},
    "outputs": {"probes": [{"type": "angle", "name": "phi2", "joint": "out"}]}})");
  const auto run = RunFile(file);
  EXPECT_EQ(run->built.redundant.size(), 3u);
  for (const Sample& sample : run->result.trajectory.samples) {
    const double phi1 = 3.0 * sample.t;
    const ProbeSnapshot snapshot{sample.t, &sample.q, &sample.v, &sample.lambda, {sample.t, 1.0}, sample.kinetic};
    const double phi2 = ProbeValues(run->file, {run->built, *run->assembly, 0}, snapshot)[0];
    EXPECT_NEAR(std::remainder(phi2 - std::atan2(std::sin(phi1) * c, std::cos(phi1)), 2.0 * kPi), 0.0, 1e-7)
        << sample.t;
  }
}

TEST(SpringDamper, PeriodAndLogarithmicDecrementFollowFromKCAndM) {
  // x = A exp(-zeta omega t) sin(omega_d t): crossings T_d / 2 apart, and the speeds at
  // crossings one period apart in the ratio exp(delta), delta = 2 pi zeta / sqrt(1 - zeta^2).
  const auto run = RunFile(LoadModelFile(Example("spring_damper.json")));
  const double k = 200.0, c = 2.0, m = 2.0;
  const double omega = std::sqrt(k / m), zeta = c / (2.0 * std::sqrt(k * m));
  const double period = 2.0 * kPi / (omega * std::sqrt(1.0 - zeta * zeta));
  const double delta = 2.0 * kPi * zeta / std::sqrt(1.0 - zeta * zeta);
  const Trajectory& traj = run->result.trajectory;
  const std::vector<double> zeros = Crossings(
      traj, [](const Sample& s) { return s.q(0); }, 0.01);
  ASSERT_GE(zeros.size(), 6u);
  EXPECT_NEAR(zeros[4] - zeros[2], period, kPeriodTolerance * period);
  // The speed at a crossing, interpolated linearly between its samples.
  const auto speed_at = [&](double t) {
    for (std::size_t i = 1; i < traj.samples.size(); ++i) {
      if (traj.samples[i].t < t) continue;
      const Sample &a = traj.samples[i - 1], &b = traj.samples[i];
      return std::abs(a.v(0) + (b.v(0) - a.v(0)) * (t - a.t) / (b.t - a.t));
    }
    return 0.0;
  };
  EXPECT_NEAR(std::log(speed_at(zeros[1]) / speed_at(zeros[3])), delta, 1e-4 * delta);
  EXPECT_NEAR(std::log(speed_at(zeros[2]) / speed_at(zeros[4])), delta, 1e-4 * delta);
}

TEST(SpinningHub, DriveTurnsTheHubAndTheBladeSpinsRigidlyAtTheEnd) {
  // The drive theta(t) is the hub's angle; at 6 rad/s after the spin-up the kinetic energy is
  // 1/2 (I_hub + I_blade) omega^2 up to the blade's small vibration.
  const auto run = RunFile(LoadModelFile(Example("spinning_hub.json")));
  const Trajectory& traj = run->result.trajectory;
  const JointEntry& motor = run->file.joints[0];
  for (const Sample& s : traj.samples) {
    const Vec3 u = s.q.segment<3>(kSlopeX);
    const double theta = motor.drive.Value(s.t);
    EXPECT_NEAR(std::remainder(std::atan2(u.y(), u.x()) - theta, 2.0 * kPi), 0.0, 1e-8) << s.t;
  }
  const double rhoA = 2700.0 * 1e-4;
  const double inertia = 0.025 + rhoA * (std::pow(1.1, 3) - std::pow(0.1, 3)) / 3.0;
  const double expected = 0.5 * inertia * 36.0;
  EXPECT_NEAR(traj.samples.back().kinetic, expected, 1e-3 * expected);
}

// A uniform steel cantilever (1 m, 10 x 10 mm, nu = 0: Euler-Bernoulli) along x, clamped at the
// origin.
constexpr double kLength = 1.0, kSide = 0.01, kE = 2.1e11, kRho = 7850.0;
Model Cantilever(int elements) {
  Model model;
  TaperedBeamSpec beam;
  beam.name = "beam";
  beam.length = kLength;
  beam.elements = elements;
  beam.section = {kSide, kSide, kSide, kSide};
  beam.material = {kE, 0.0, kRho, 0.0};
  beam.formulation = Formulation::kEnhanced;
  const int body = model.AddTaperedBeam(beam);
  const int root = model.bodies()[static_cast<std::size_t>(body)].nodes.front();
  model.AddConstraint(MakeClamp(root, model.node_reference(root)));
  return model;
}
int Tip(const Model& model) { return model.bodies().front().nodes.back(); }

// The lowest root lambda = beta L of the frequency equation of a cantilever with a tip mass
// (mu = M / (rho A L)) and rotary inertia (j = J / (rho A L^3)):
// 1 + cos cosh + mu l (cos sinh - sin cosh) - j l^3 (cosh sin + sinh cos) + mu j l^4 (1 - cos cosh),
// by bisection on (0.1, 1.9) (below the clamped-free 1.875).
double TipMassRoot(double mu, double j) {
  const auto f = [&](double l) {
    const double c = std::cos(l), s = std::sin(l), ch = std::cosh(l), sh = std::sinh(l);
    return 1.0 + c * ch + mu * l * (c * sh - s * ch) - j * l * l * l * (ch * s + sh * c) +
           mu * j * l * l * l * l * (1.0 - c * ch);
  };
  double a = 0.1, b = 1.9;
  for (int i = 0; i < 100; ++i) {
    const double m = 0.5 * (a + b);
    (f(a) * f(m) <= 0.0 ? b : a) = m;
  }
  return 0.5 * (a + b);
}

// The first bending frequency [rad/s] of the modal analysis.
double FirstFrequency(const Model& model) {
  const Assembly assembly(model);
  ModalSettings settings;
  settings.modes = 4;
  const ModalResult r =
      ComputeModes(assembly, model.reference(), Eigen::VectorXd::Zero(assembly.num_lambda()), settings);
  EXPECT_TRUE(r.report.ok()) << r.report.message;
  return r.modes.front().omega_rad_s;
}

// The mesh's own error against Euler-Bernoulli (measured on the bare cantilever: 7e-4 at 16
// elements, 1.2e-4 at 32, second order) mostly cancels in the ratio to the bare cantilever's
// frequency on the same mesh, which is compared (1.8e-4 left at 16 elements).
constexpr double kFrequencyTolerance = 1e-4;
constexpr int kElements = 32;
const double kBeamMass = kRho * kSide * kSide * kLength;

TEST(TipMass, PointMassOnACantileverFollowsTheFrequencyEquation) {
  Model model = Cantilever(kElements);
  const double mass = 0.5 * kBeamMass;
  model.AddPointMass(Tip(model), mass);
  const double omega = FirstFrequency(model), bare = FirstFrequency(Cantilever(kElements));
  const double ratio = std::pow(TipMassRoot(mass / kBeamMass, 0.0) / TipMassRoot(0.0, 0.0), 2);
  EXPECT_NEAR(omega / bare, ratio, kFrequencyTolerance * ratio);
  // Rayleigh's estimate with the static deflection shape (effective mass 33/140 of the beam's)
  // bounds it from above, within 1 %.
  const double rayleigh =
      std::sqrt(3.0 * kE * std::pow(kSide, 4) / 12.0 / std::pow(kLength, 3) / (mass + 33.0 / 140.0 * kBeamMass));
  EXPECT_GE(rayleigh, omega);
  EXPECT_LE(rayleigh, 1.01 * omega);
}

// A rigid body welded (fixed) to the tip with its centre at the tip node.
RigidBodySpec TipBody(const Model& model) {
  RigidBodySpec body;
  body.name = "mass";
  body.mass = 0.4 * kBeamMass;
  body.inertia = Vec3(1e-6, 2e-3 * body.mass, 2e-3 * body.mass).asDiagonal();
  body.position = NodePosition(model.reference(), Tip(model));
  return body;
}
void Weld(Model& model, const RigidBodySpec& spec) {
  const int body = model.rigid_bodies()[static_cast<std::size_t>(model.AddRigidBody(spec))].node;
  JointSpec fixed;
  fixed.type = JointType::kFixed;
  fixed.node = {Tip(model), model.node_reference(Tip(model)), "beam:end"};
  fixed.to = {body, model.node_reference(body), "mass"};
  fixed.point = spec.position;
  model.AddConstraint(MakeJoint(fixed));
}

TEST(TipMass, WeldedRigidBodyFollowsTheFrequencyEquationWithRotaryInertia) {
  Model model = Cantilever(kElements);
  const RigidBodySpec body = TipBody(model);
  Weld(model, body);
  const double omega = FirstFrequency(model), bare = FirstFrequency(Cantilever(kElements));
  const double lambda = TipMassRoot(body.mass / kBeamMass, body.inertia(2, 2) / (kBeamMass * kLength * kLength));
  const double ratio = std::pow(lambda / TipMassRoot(0.0, 0.0), 2);
  EXPECT_NEAR(omega / bare, ratio, kFrequencyTolerance * ratio);
}

TEST(TipMass, WeldedRigidBodyWeighsAsATipForce) {
  // Under gravity, the body at the tip loads the beam as the force M g there.
  Model with_body = Cantilever(8), with_force = Cantilever(8);
  const RigidBodySpec body = TipBody(with_body);
  Weld(with_body, body);
  const Vec3 g(0.0, 0.0, -kG);
  with_body.AddGravity({g, {}});
  with_force.AddGravity({g, {}});
  with_force.AddNodalForce({Tip(with_force), body.mass * g, {}});
  const Assembly a(with_body), b(with_force);
  const StaticResult ra = SolveStatics(a), rb = SolveStatics(b);
  ASSERT_TRUE(ra.report.ok() && rb.report.ok());
  const Vec3 tip_a = NodePosition(ra.q, Tip(with_body)), tip_b = NodePosition(rb.q, Tip(with_force));
  // Both solved to the statics tolerance (1e-10 relative residual).
  EXPECT_LE((tip_a - tip_b).norm(), 1e-9 * kLength);
  EXPECT_GT((tip_b - NodePosition(with_force.reference(), Tip(with_force))).norm(), 1e-3);
}

TEST(FixedJoint, BeamWeldedToARigidBodyIsAsStiffAsAClampOnEveryMesh) {
  // A deep cantilever (10 m, 77.46 x 5.164 mm: the spin-up's blade) welded at its root to a rigid
  // body that is welded to the ground, under a tip force in its stiff plane: the weld holds the
  // root section as a clamp does, written either way round. (A weld on the beam's tangent r_x
  // instead of its section left the section free to turn, held only by the shear of the first
  // element: 2 % softer at 80 elements, more the finer the mesh.) The clamp also fixes the root's
  // stretch and shear; their effect is below 1e-5 here.
  for (int elements : {10, 80}) {
    for (const char* weld :
         {R"({"type": "fixed", "node": "beam:start", "to": "hub"})",
          R"({"type": "fixed", "node": "hub", "to": "beam:start"})", R"({"type": "clamp", "node": "beam:start"})"}) {
      SCOPED_TRACE(std::to_string(elements) + " elements, " + weld);
      const std::string text = R"({"version": 2,
        "materials": [{"name": "al", "E": 7e10, "nu": 0, "rho": 3000}],
        "bodies": [{"name": "hub", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1, 0, 0, 0]},
                   {"name": "beam", "material": "al", "length": 10, "elements": )" +
                               std::to_string(elements) + R"(,
                    "section": {"a0": 0.07746, "a1": 0.07746, "b0": 0.005164, "b1": 0.005164}}],
        "joints": [{"type": "fixed", "node": "hub", "to": "ground"}, )" +
                               weld + R"(],
        "loads": [{"type": "force", "node": "beam:end", "force": [0, 1, 0]}],
        "analysis": {"type": "static"}})";
      const auto run = RunFile(ReadModelFileText(text));
      const Model& model = run->built.model;
      const double tip = NodePosition(run->result.statics.q, model.bodies().front().nodes.back()).y();
      // Timoshenko: P L^3 / (3 E I) + P L / (k G A) = 0.02381 m; the mesh's own error at 10
      // elements is -2.5e-3, at 80 below 1e-5.
      EXPECT_NEAR(tip, 0.02381, (elements == 10 ? 3e-3 : 1e-4) * 0.02381);
    }
  }
}

}  // namespace
}  // namespace ancf
