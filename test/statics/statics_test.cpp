// Statics: cantilevers against beam theory (uniform and the paper's tapered beam, small and large
// end moments), equilibrium of the reactions, welded and prescribed-motion models, and clean
// failure reports.
#include "engine/statics/statics.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "constraints/all.hpp"
#include "engine/model/dofs.hpp"
#include "engine/model/kinematics.hpp"
#include "engine/theory/beam_theory.hpp"

namespace ancf {
namespace {

struct Tip {
  Vec3 displacement;
  Vec3 rotation;
  StaticResult result;
};

TaperedBeamSpec Beam(int elements, const Section& section, Taper taper = Taper::kII) {
  TaperedBeamSpec spec;
  spec.elements = elements;
  spec.section = section;
  spec.material.nu = 0.0;
  spec.taper = taper;
  return spec;
}

// Cantilever clamped at x = 0 with a follower moment M and dead force F at the tip.
Tip SolveCantilever(const TaperedBeamSpec& spec, const Vec3& F, const Vec3& M, const StaticSettings& settings = {}) {
  Model model;
  model.AddTaperedBeam(spec);
  const int tip = model.num_nodes() - 1;
  model.AddConstraint(MakeClamp(0, model.node_reference(0)));
  if (!F.isZero(0.0)) model.AddNodalForce({tip, F, {}});
  if (!M.isZero(0.0)) model.AddNodalMoment({tip, M, {}});
  const Assembly assembly(model);
  Tip out;
  out.result = SolveStatics(assembly, settings);
  out.displacement = NodePosition(out.result.q, tip) - NodePosition(model.reference(), tip);
  out.rotation = NodeRotation(out.result.q, model.reference(), tip);
  return out;
}

const Section kUniform10mm{0.01, 0.01, 0.01, 0.01};
const Section kPaper{0.01, 0.03, 0.01, 0.03};

// Beam-theory agreement demanded by the issue, relative.
constexpr double kUniformTolerance = 5e-3;
constexpr double kTaperedSmallTolerance = 1e-2;
constexpr double kElasticaTolerance = 2e-2;

TEST(StaticsCantilever, UniformTipForceMatchesTimoshenkoAt16Elements) {
  // L/h = 100, nu = 0, a small force: linear Timoshenko (Cowper k = 5/6).
  const Vec3 F(0.0, 0.0, 2.0);
  const Tip tip = SolveCantilever(Beam(16, kUniform10mm), F, Vec3::Zero());
  ASSERT_TRUE(tip.result.report.ok()) << tip.result.report.message;
  const double E = 2.1e11, I = std::pow(0.01, 4) / 12.0, A = 1e-4, G = E / 2.0;
  const double expected = 2.0 / (3.0 * E * I) + 2.0 / (5.0 / 6.0 * G * A);
  EXPECT_NEAR(tip.displacement.z() / expected, 1.0, kUniformTolerance) << tip.displacement.transpose();
  const CantileverResponse theory =
      LinearCantilever({1.0, kUniform10mm, Material{2.1e11, 0.0, 7850, 0}}, F, Vec3::Zero(), true);
  EXPECT_NEAR(theory.tip_displacement.z(), expected, 1e-12 * expected);
}

TEST(StaticsCantilever, UniformEndMomentMatchesEulerBernoulli) {
  // M L^2 / (2 E I) and M L / (E I). The rotation is read from r_x at the tip, which also carries
  // the local shear of the loaded node (of order h^2 / (L l_element)); L/h = 100 keeps it small.
  const double M = 0.5, E = 2.1e11, I = std::pow(0.01, 4) / 12.0;
  for (int elements : {4, 16}) {
    const Tip tip = SolveCantilever(Beam(elements, kUniform10mm), Vec3::Zero(), Vec3(0.0, 0.0, M));
    ASSERT_TRUE(tip.result.report.ok()) << tip.result.report.message;
    EXPECT_NEAR(tip.displacement.y() / (M / (2.0 * E * I)), 1.0, kUniformTolerance) << elements;
    EXPECT_NEAR(tip.rotation.z() / (M / (E * I)), 1.0, kUniformTolerance) << elements;
    EXPECT_NEAR(tip.rotation.x(), 0.0, 1e-12);
  }
}

TEST(StaticsCantilever, TaperedSmallMomentConvergesBelowOnePercentForEveryVariant) {
  // docs/validation.md, section 1.4: M = 1.09038 N m gives v = 8.0769230769e-4 m.
  const double M = 1.09038, v_ref = 8.0769230769e-4;
  for (Taper taper : {Taper::kI, Taper::kII, Taper::kIIConsistent}) {
    double previous = 1.0;
    for (int elements : {2, 4, 8, 16, 32}) {
      const Tip tip = SolveCantilever(Beam(elements, kPaper, taper), Vec3::Zero(), Vec3(0.0, 0.0, M));
      ASSERT_TRUE(tip.result.report.ok()) << tip.result.report.message;
      const double error = std::abs(tip.displacement.y() - v_ref) / v_ref;
      EXPECT_LT(error, previous) << ToString(taper) << " " << elements << " elements";
      previous = error;
    }
    EXPECT_LT(previous, kTaperedSmallTolerance) << ToString(taper);
  }
}

TEST(StaticsCantilever, TaperedLargeMomentApproachesTheElastica) {
  // M = 1090.38 N m turns the tip by 1 rad (docs/validation.md, section 1.4).
  const double M = 1090.38;
  const CantileverResponse elastica = ElasticaEndMoment({1.0, kPaper, Material{2.1e11, 0.0, 7850, 0}}, M);
  ASSERT_NEAR(elastica.tip_rotation.z(), 1.0, 1e-5);
  for (Taper taper : {Taper::kI, Taper::kII, Taper::kIIConsistent}) {
    const Tip tip = SolveCantilever(Beam(32, kPaper, taper), Vec3::Zero(), Vec3(0.0, 0.0, M));
    ASSERT_TRUE(tip.result.report.ok()) << tip.result.report.message;
    const double error = (tip.displacement - elastica.tip_displacement).norm() / elastica.tip_displacement.norm();
    EXPECT_LT(error, kElasticaTolerance) << ToString(taper) << " " << tip.displacement.transpose();
    EXPECT_NEAR(tip.rotation.z(), 1.0, kElasticaTolerance) << ToString(taper);
  }
}

TEST(StaticsEquilibrium, ClampReactionBalancesForceAndMoment) {
  const Vec3 F(30.0, -200.0, 100.0), M(20.0, 50.0, -300.0);
  Model model;
  model.AddTaperedBeam(Beam(6, kPaper));
  const int tip = model.num_nodes() - 1;
  model.AddConstraint(MakeClamp(0, model.node_reference(0)));
  model.AddNodalForce({tip, F, {}});
  model.AddNodalMoment({tip, M, {}});
  const Assembly assembly(model);
  const StaticResult r = SolveStatics(assembly);
  ASSERT_TRUE(r.report.ok()) << r.report.message;
  // Sum of the position rows: lambda_r = F (internal forces are translation invariant).
  const Vec3 reaction_force = -r.lambda.segment<3>(0);
  EXPECT_LT((reaction_force + F).norm(), 1e-8 * F.norm());
  // Moments about the origin: sum_k x_k x lambda_k over the clamp's four nodal vectors equals the
  // applied r_tip x F + M (internal forces are rotation invariant).
  Vec3 clamp_moment = Vec3::Zero();
  for (int k = 0; k < 4; ++k) {
    clamp_moment += Vec3(r.q.segment<3>(3 * k)).cross(Vec3(r.lambda.segment<3>(3 * k)));
  }
  const Vec3 applied = NodePosition(r.q, tip).cross(F) + M;
  EXPECT_LT((clamp_moment - applied).norm(), 1e-8 * applied.norm()) << clamp_moment.transpose();
}

TEST(StaticsJoints, TwoBeamsWeldedEndToEndBehaveAsOneBeam) {
  const Vec3 F(0.0, 5.0, 0.0);
  const Section s{0.02, 0.02, 0.02, 0.02};
  // One beam of 1.5 m with 6 elements.
  TaperedBeamSpec whole = Beam(6, s);
  whole.length = 1.5;
  const Tip one = SolveCantilever(whole, F, Vec3::Zero());
  // Two beams (1 m with 4 elements, 0.5 m with 2 elements) welded at x = 1.
  Model model;
  TaperedBeamSpec first = Beam(4, s), second = Beam(2, s);
  second.length = 0.5;
  second.start = Vec3(1.0, 0.0, 0.0);
  const int a = model.AddTaperedBeam(first), b = model.AddTaperedBeam(second);
  model.AddConstraint(MakeClamp(0, model.node_reference(0)));
  model.AddConstraint(MakeNodeWeld(model.bodies()[a].nodes.back(), model.bodies()[b].nodes.front()));
  const int tip = model.bodies()[b].nodes.back();
  model.AddNodalForce({tip, F, {}});
  const Assembly assembly(model);
  const StaticResult r = SolveStatics(assembly);
  ASSERT_TRUE(r.report.ok()) << r.report.message;
  const Vec3 u = NodePosition(r.q, tip) - NodePosition(model.reference(), tip);
  EXPECT_LT((u - one.displacement).norm(), 1e-8 * one.displacement.norm()) << u.transpose();
}

TEST(StaticsJoints, PrescribedTipMotionAndNodeSphericalJoint) {
  // A clamped beam whose tip y coordinate is driven to 1 cm: the reaction is the force that
  // a tip load would need for the same deflection, and the spherical joint to a second short
  // beam carries it along.
  const Section s{0.01, 0.01, 0.01, 0.01};
  Model model;
  const int a = model.AddTaperedBeam(Beam(8, s));
  TaperedBeamSpec extension = Beam(2, s);
  extension.start = Vec3(1.0, 0.0, 0.0);
  extension.length = 0.2;
  const int b = model.AddTaperedBeam(extension);
  const int tip = model.bodies()[a].nodes.back();
  model.AddConstraint(MakeClamp(0, model.node_reference(0)));
  const double target = 0.01;
  const int drive = model.AddConstraint(MakePrescribedMotion(tip, 1, 0.0, target, TimeFunction{}));
  model.AddConstraint(MakeNodeSpherical(tip, model.bodies()[b].nodes.front()));
  // Without load the extension could swing and twist freely about the joint (a mechanism: the
  // static tangent is singular). Its far node is held at the translated position's y and z and
  // untwisted, which the rigidly translated extension satisfies with zero reactions.
  const int far = model.bodies()[b].nodes.back();
  model.AddConstraint(MakePrescribedMotion(far, 1, 0.0, target, TimeFunction{}));
  model.AddConstraint(MakePrescribedMotion(far, 2, 0.0, 0.0, TimeFunction{}));
  model.AddConstraint(MakeTorsionLock(far, model.node_reference(far)));
  const Assembly assembly(model);
  const StaticResult r = SolveStatics(assembly);
  ASSERT_TRUE(r.report.ok()) << r.report.message;
  EXPECT_NEAR(NodePosition(r.q, tip).y(), target, 1e-12);
  // The free extension rides on the joint: its first node is where the tip is.
  EXPECT_LT((NodePosition(r.q, model.bodies()[b].nodes.front()) - NodePosition(r.q, tip)).norm(), 1e-12);
  // Reaction of the drive: the tip force giving that deflection, P = target 3 E I / L^3 (the
  // extension is unloaded), within the beam-theory tolerance.
  const double EI = 2.1e11 * std::pow(0.01, 4) / 12.0;
  const double P = -r.lambda(assembly.constraint_offset(drive));
  EXPECT_NEAR(P / (target * 3.0 * EI), 1.0, kUniformTolerance);
}

TEST(StaticsLoadSteps, TakesExactlyTheRequestedSteps) {
  // Load factors k/K without a sliver step from accumulated round-off.
  for (int steps : {3, 7, 10}) {
    StaticSettings settings;
    settings.load_steps = steps;
    const Tip tip = SolveCantilever(Beam(4, kPaper), Vec3::Zero(), Vec3(0.0, 0.0, 10.0), settings);
    ASSERT_TRUE(tip.result.report.ok()) << tip.result.report.message;
    EXPECT_EQ(tip.result.steps.size(), static_cast<std::size_t>(steps));
    EXPECT_EQ(tip.result.steps.back().load_factor, 1.0);
  }
}

TEST(StaticsFailure, OneLoadStepWithATinyIterationLimitFailsCleanly) {
  StaticSettings settings;
  settings.load_steps = 1;
  settings.max_iterations = 1;
  settings.min_step_fraction = 0.5;
  const Tip tip = SolveCantilever(Beam(8, kPaper), Vec3::Zero(), Vec3(0.0, 0.0, 1000.0), settings);
  EXPECT_FALSE(tip.result.report.ok());
  EXPECT_EQ(tip.result.report.flag, "KIN_MAXITER_REACHED");
  EXPECT_EQ(tip.result.report.status, SolveReport::Status::kNoConvergence);
  EXPECT_NE(tip.result.report.message.find("did not converge beyond load factor"), std::string::npos)
      << tip.result.report.message;
  EXPECT_EQ(tip.result.load_factor, 0.0);
  EXPECT_TRUE(tip.result.q.allFinite());
}

TEST(StaticsFailure, StepBoundStopsAtTheLastConvergedLoadFactor) {
  StaticSettings settings;
  settings.load_steps = 10;
  settings.max_steps = 4;
  const Tip tip = SolveCantilever(Beam(4, kPaper), Vec3::Zero(), Vec3(0.0, 0.0, 10.0), settings);
  EXPECT_FALSE(tip.result.report.ok());
  EXPECT_EQ(tip.result.report.flag, "MAX_STEPS");
  EXPECT_EQ(tip.result.report.status, SolveReport::Status::kStepLimit);
  EXPECT_NE(tip.result.report.message.find("max_steps = 4"), std::string::npos) << tip.result.report.message;
  // Four accepted steps of 0.1 (a small moment needs no bisection), to round-off of the sum.
  constexpr double kLoadFactorRoundOff = 1e-12;
  EXPECT_NEAR(tip.result.load_factor, 0.4, kLoadFactorRoundOff);
  EXPECT_EQ(tip.result.steps.size(), 4u);
  EXPECT_TRUE(tip.result.q.allFinite());
}

TEST(StaticsFailure, WallTimeBoundStopsBeforeTheNextLoadStep) {
  StaticSettings settings;
  settings.max_seconds = 1e-9;
  const Tip tip = SolveCantilever(Beam(4, kPaper), Vec3::Zero(), Vec3(0.0, 0.0, 10.0), settings);
  EXPECT_FALSE(tip.result.report.ok());
  EXPECT_EQ(tip.result.report.flag, "MAX_SECONDS");
  EXPECT_EQ(tip.result.report.status, SolveReport::Status::kTimeLimit);
  EXPECT_NE(tip.result.report.message.find("max_seconds = 1e-09 s"), std::string::npos) << tip.result.report.message;
  EXPECT_EQ(tip.result.load_factor, 0.0);
}

TEST(StaticsFailure, InvertedElementIsNamedWithKinsolsFlag) {
  // 1e9 N m at the tip of the 10 mm -> 30 mm beam folds an element onto itself (det F <= 0)
  // in the first increment already.
  const Tip tip = SolveCantilever(Beam(2, kPaper), Vec3::Zero(), Vec3(0.0, 0.0, 1e9));
  EXPECT_FALSE(tip.result.report.ok());
  EXPECT_EQ(tip.result.report.flag, "KIN_REPTD_SYSFUNC_ERR");
  EXPECT_EQ(tip.result.report.status, SolveReport::Status::kEvaluationFailed);
  EXPECT_NE(tip.result.report.message.find("inverted element"), std::string::npos) << tip.result.report.message;
  EXPECT_TRUE(tip.result.q.allFinite());
}

TEST(StaticsSettingsValidation, RejectsBadBounds) {
  StaticSettings s;
  s.max_steps = 0;
  EXPECT_THROW(Validate(s), std::invalid_argument);
  s = {};
  s.max_seconds = 0.0;
  EXPECT_THROW(Validate(s), std::invalid_argument);
  s = {};
  s.max_seconds = std::nan("");
  EXPECT_THROW(Validate(s), std::invalid_argument);
}

TEST(StaticsFailure, RedundantConstraintsAreReportedBeforeSolving) {
  Model model;
  model.AddTaperedBeam(Beam(2, kPaper));
  model.AddConstraint(MakeClamp(0, model.node_reference(0)));
  model.AddConstraint(MakeSphericalToGround(0, Vec3::Zero()));
  const Assembly assembly(model);
  try {
    SolveStatics(assembly);
    FAIL() << "redundant constraints accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("constraint 1 (spherical"), std::string::npos) << e.what();
  }
}

TEST(StaticsSettings, RejectsOutOfRangeValues) {
  StaticSettings s;
  s.load_steps = 0;
  EXPECT_THROW(Validate(s), std::invalid_argument);
  s = {};
  s.tolerance = 0.0;
  EXPECT_THROW(Validate(s), std::invalid_argument);
  s = {};
  s.min_step_fraction = 2.0;
  EXPECT_THROW(Validate(s), std::invalid_argument);
}

}  // namespace
}  // namespace ancf

namespace ancf {
namespace {

// ---- Scale-free convergence: the residual floor follows the coordinates and the load ----

TEST(StaticsScale, ABeamFarFromTheOriginConvergesToTheSameAnswer) {
  // The paper's cantilever under 1000 N m at the origin and 1 km and 10 km away: the round-off of
  // coordinates of 1e4 m (about 2e-12 m) enters every strain, so the residual floor grows with
  // them; the tip moves the same to that round-off (1e-12 m per m of distance, over the 0.66 m
  // the tip moves: 1e-8 relative at 10 km).
  constexpr double kRoundOffPerMeter = 1e-12;
  const Tip here = SolveCantilever(Beam(8, kPaper), Vec3::Zero(), Vec3(0.0, 0.0, 1000.0));
  ASSERT_TRUE(here.result.report.ok()) << here.result.report.message;
  for (double distance : {1e3, 1e4}) {
    TaperedBeamSpec far = Beam(8, kPaper);
    far.start = Vec3(distance, 0.0, 0.0);
    const Tip there = SolveCantilever(far, Vec3::Zero(), Vec3(0.0, 0.0, 1000.0));
    ASSERT_TRUE(there.result.report.ok()) << distance << " m: " << there.result.report.message;
    EXPECT_LT((there.displacement - here.displacement).norm(), kRoundOffPerMeter * distance * 1e3) << distance;
    EXPECT_NEAR(there.rotation.z(), here.rotation.z(), 1e-6) << distance;
  }
}

TEST(StaticsScale, ATinyLoadMovesTheBeamLinearly) {
  // A load far below the round-off of the internal forces of a steel beam (1e-14 E A = 2e-7 N)
  // still moves it: the response is linear in the load, 1e-6 N m against 1e-3 N m scaled (the
  // nonlinear terms are a relative 1e-6 of the larger; the smaller one is resolved to the
  // round-off of the slopes, 1e-16 against its 3e-9 rad: 1e-7 relative, and better than 1e-5).
  constexpr double kLinearity = 1e-5;
  const Tip small = SolveCantilever(Beam(4, kPaper), Vec3::Zero(), Vec3(0.0, 0.0, 1e-6));
  const Tip larger = SolveCantilever(Beam(4, kPaper), Vec3::Zero(), Vec3(0.0, 0.0, 1e-3));
  ASSERT_TRUE(small.result.report.ok()) << small.result.report.message;
  ASSERT_TRUE(larger.result.report.ok()) << larger.result.report.message;
  ASSERT_GT(small.rotation.z(), 0.0);
  EXPECT_NEAR(small.rotation.z() / 1e-6, larger.rotation.z() / 1e-3, kLinearity * larger.rotation.z() / 1e-3);
  EXPECT_NEAR(small.displacement.y() / 1e-6, larger.displacement.y() / 1e-3,
              kLinearity * larger.displacement.y() / 1e-3);
  // 1e-9 N m, below the floor (the tip turns 4e-13 rad, some 2000 units in the last place of a
  // unit slope): not zero, and linear to that resolution (1e-2 with margin).
  constexpr double kTinyResolution = 1e-2;
  const Tip tiny = SolveCantilever(Beam(4, kPaper), Vec3::Zero(), Vec3(0.0, 0.0, 1e-9));
  ASSERT_TRUE(tiny.result.report.ok()) << tiny.result.report.message;
  EXPECT_NEAR(tiny.rotation.z() / 1e-9, larger.rotation.z() / 1e-3, kTinyResolution * larger.rotation.z() / 1e-3);
  // A stiffer material in the same way: E = 1e18 Pa under 1 N m (strains of 1e-11).
  TaperedBeamSpec stiff = Beam(4, kPaper);
  stiff.material.E = 1e18;
  const Tip hard = SolveCantilever(stiff, Vec3::Zero(), Vec3(0.0, 0.0, 1.0));
  ASSERT_TRUE(hard.result.report.ok()) << hard.result.report.message;
  EXPECT_NEAR(hard.rotation.z() / 1.0, larger.rotation.z() / 1e-3 * 2.1e11 / 1e18, 1e-3 * hard.rotation.z());
}

}  // namespace
}  // namespace ancf
