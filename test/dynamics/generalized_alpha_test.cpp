// Generalized-alpha / HHT / Newmark stepper on the paper's pendulum (docs/validation.md, section 1.3): the tapered
// steel beam pinned (spherical joint) at its 10 mm end, released horizontally under gravity. The stiff beam against the
// rigid physical pendulum (docs/validation.md, section 1), second-order convergence, energy behaviour of the schemes,
// constraint satisfaction, failure reports, output bookkeeping and validation of the settings.
#include "engine/dynamics/generalized_alpha.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "constraints/spherical_to_ground.hpp"
#include "engine/base/format.hpp"
#include "engine/model/kinematics.hpp"
#include "test/support/pendulum_fixture.hpp"

namespace ancf {
namespace {

// Young's moduli [Pa]: the paper's steel, 100x stiffer (nearly rigid), 1000x softer (flexible).
constexpr double kSteelE = 2.1e11;
constexpr double kStiffE = 2.1e13;
constexpr double kFlexibleE = 2.1e8;

using test::kMgd;
using test::kRigidAngleAtHalfSecond;
using test::kRigidVerticalTime;
using test::Pendulum;

DynamicSettings Span(double t_end, double output_dt) {
  DynamicSettings dyn;
  dyn.t_end = t_end;
  dyn.output_dt = output_dt;
  return dyn;
}

GeneralizedAlphaSettings Scheme(AlphaScheme scheme, double dt) {
  GeneralizedAlphaSettings settings;
  settings.scheme = scheme;
  settings.dt = dt;
  return settings;
}

Trajectory Swing(double E, int elements, const DynamicSettings& dyn, const GeneralizedAlphaSettings& settings,
                 const SampleCallback& on_sample = {}) {
  const Model model = Pendulum(E, elements);
  const Assembly assembly(model);
  return IntegrateGeneralizedAlpha(assembly, dyn, settings, on_sample);
}

// Chord angle below the horizontal [rad] of the chord from the pin (node 0) to the last node.
double ChordAngle(const Eigen::VectorXd& q, int last_node) {
  const Vec3 chord = NodePosition(q, last_node) - NodePosition(q, 0);
  return std::atan2(-chord.y(), chord.x());
}

// The sample at time t (output times are exact: t0 + k output_dt).
const Sample& SampleAt(const Trajectory& trajectory, double t) {
  for (const Sample& s : trajectory.samples) {
    if (std::abs(s.t - t) <= 1e-12) return s;
  }
  ADD_FAILURE() << "no sample at t = " << t;
  return trajectory.samples.back();
}

// First time the chord angle reaches pi/2 (linear interpolation between samples) [s]; NaN if never.
double VerticalTime(const Trajectory& trajectory, int last_node) {
  const double vertical = 0.5 * std::numbers::pi;
  for (std::size_t i = 1; i < trajectory.samples.size(); ++i) {
    const Sample& a = trajectory.samples[i - 1];
    const Sample& b = trajectory.samples[i];
    const double phi_a = ChordAngle(a.q, last_node), phi_b = ChordAngle(b.q, last_node);
    if (phi_a < vertical && phi_b >= vertical) return a.t + (vertical - phi_a) / (phi_b - phi_a) * (b.t - a.t);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// max_k |E_total(t_k) - E_total(t0)| over the samples [J].
double EnergyDrift(const Trajectory& trajectory) {
  double drift = 0.0;
  for (const Sample& s : trajectory.samples)
    drift = std::max(drift, std::abs(s.total - trajectory.samples.front().total));
  return drift;
}

bool AllFinite(const Sample& s) {
  return s.q.allFinite() && s.v.allFinite() && s.lambda.allFinite() && std::isfinite(s.total) &&
         std::isfinite(s.phi_max) && std::isfinite(s.phi_dot_max);
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// ---- The paper's numbers: the stiff beam is the rigid pendulum ----

TEST(GeneralizedAlphaPendulum, StiffBeamFollowsTheRigidPendulum) {
  // Accuracy demanded of the stiff ANCF pendulum: 1e-3 rad on the angle and 1e-3 s on the time of
  // the vertical (the ANCF beam itself is within 3e-5 rad of the rigid body, docs/validation.md, section 1,
  // and the integration error at dt = 5e-4 s is of order 1e-5 rad; measured 2.3e-6 rad, 5e-7 s).
  constexpr double kAngleTolerance = 1e-3;  // absolute [rad]
  constexpr double kTimeTolerance = 1e-3;   // absolute [s]
  GeneralizedAlphaSettings settings = Scheme(AlphaScheme::kGeneralizedAlpha, 5e-4);
  settings.rho_inf = 0.8;
  const Trajectory tr = Swing(kStiffE, 4, Span(0.6, 1e-3), settings);
  ASSERT_TRUE(tr.report.ok()) << tr.report.message;
  const double angle = ChordAngle(SampleAt(tr, 0.5).q, 4);
  const double vertical = VerticalTime(tr, 4);
  RecordProperty("angle_at_0.5s", FormatNumber(angle));
  RecordProperty("vertical_time", FormatNumber(vertical));
  EXPECT_NEAR(angle, kRigidAngleAtHalfSecond, kAngleTolerance);
  EXPECT_NEAR(vertical, kRigidVerticalTime, kTimeTolerance);
}

// ---- Convergence order ----

// Tip-position errors of runs with the given steps against the last (much finer) one: the RMS
// over all common output times of |r_tip - r_tip,ref| [m].
std::vector<double> TipErrors(double E, int elements, const std::vector<double>& steps, double reference_step,
                              const DynamicSettings& dyn) {
  const Model model = Pendulum(E, elements);
  const Assembly assembly(model);
  const Trajectory reference =
      IntegrateGeneralizedAlpha(assembly, dyn, Scheme(AlphaScheme::kGeneralizedAlpha, reference_step));
  EXPECT_TRUE(reference.report.ok()) << reference.report.message;
  std::vector<double> errors;
  for (double dt : steps) {
    const Trajectory tr = IntegrateGeneralizedAlpha(assembly, dyn, Scheme(AlphaScheme::kGeneralizedAlpha, dt));
    EXPECT_TRUE(tr.report.ok()) << tr.report.message;
    EXPECT_EQ(tr.samples.size(), reference.samples.size());
    double sum = 0.0;
    for (std::size_t k = 0; k < std::min(tr.samples.size(), reference.samples.size()); ++k) {
      sum += (NodePosition(tr.samples[k].q, elements) - NodePosition(reference.samples[k].q, elements)).squaredNorm();
    }
    errors.push_back(std::sqrt(sum / static_cast<double>(reference.samples.size())));
  }
  return errors;
}

TEST(GeneralizedAlphaOrder, HalvingTheStepQuartersTheErrorOnTheFlexiblePendulum) {
  // A second-order method divides the error by 4 per halving; [3, 5] allows the pre-asymptotic
  // contribution of the bending and axial modes with omega h ~ 1 (up to ~600 rad/s on 8
  // elements). The error at one instant mixes those vibrations with changing signs (measured
  // ratios 6.1 and 2.8 at t = 0.5 s), so the RMS over every 4 ms output is used (measured 3.29,
  // 3.31).
  constexpr double kMinRatio = 3.0;
  constexpr double kMaxRatio = 5.0;
  const std::vector<double> e = TipErrors(kFlexibleE, 8, {4e-3, 2e-3, 1e-3}, 1.25e-4, Span(0.5, 4e-3));
  ASSERT_EQ(e.size(), 3u);
  RecordProperty("flexible_errors", FormatNumber(e[0]) + " " + FormatNumber(e[1]) + " " + FormatNumber(e[2]));
  EXPECT_GE(e[0] / e[1], kMinRatio) << e[0] << " " << e[1];
  EXPECT_LE(e[0] / e[1], kMaxRatio) << e[0] << " " << e[1];
  EXPECT_GE(e[1] / e[2], kMinRatio) << e[1] << " " << e[2];
  EXPECT_LE(e[1] / e[2], kMaxRatio) << e[1] << " " << e[2];
}

TEST(GeneralizedAlphaOrder, HalvingTheStepQuartersTheErrorOnTheStiffPendulum) {
  // The nearly rigid beam has no resolved vibrations: clean second order (measured ratios 4.01,
  // 4.04), so the band is tight.
  constexpr double kMinRatio = 3.5;
  constexpr double kMaxRatio = 4.5;
  const std::vector<double> e = TipErrors(kStiffE, 4, {4e-3, 2e-3, 1e-3}, 1.25e-4, Span(0.5, 4e-3));
  ASSERT_EQ(e.size(), 3u);
  RecordProperty("stiff_errors", FormatNumber(e[0]) + " " + FormatNumber(e[1]) + " " + FormatNumber(e[2]));
  EXPECT_GE(e[0] / e[1], kMinRatio) << e[0] << " " << e[1];
  EXPECT_LE(e[0] / e[1], kMaxRatio) << e[0] << " " << e[1];
  EXPECT_GE(e[1] / e[2], kMinRatio) << e[1] << " " << e[2];
  EXPECT_LE(e[1] / e[2], kMaxRatio) << e[1] << " " << e[2];
}

// ---- Energy ----

TEST(GeneralizedAlphaEnergy, GeneralizedAlphaKeepsTheEnergyOfTheSteelPendulum) {
  // The numerical damping of rho_inf = 0.8 acts on the unresolved high modes only, which carry
  // almost no energy: bound 1e-3 m g d (absolute, over 2 s, one full swing; measured 1.1e-5).
  constexpr double kDriftTolerance = 1e-3 * kMgd;  // absolute [J]
  GeneralizedAlphaSettings settings = Scheme(AlphaScheme::kGeneralizedAlpha, 1e-3);
  settings.rho_inf = 0.8;
  const Trajectory tr = Swing(kSteelE, 4, Span(2.0, 1e-2), settings);
  ASSERT_TRUE(tr.report.ok()) << tr.report.message;
  RecordProperty("drift_over_mgd", FormatNumber(EnergyDrift(tr) / kMgd));
  EXPECT_LT(EnergyDrift(tr), kDriftTolerance);
}

TEST(GeneralizedAlphaEnergy, NewmarkKeepsTheEnergyOfTheFlexiblePendulum) {
  // The trapezoidal rule has no numerical damping; on the flexible pendulum its energy error is
  // the O(h^2) oscillation of the discrete energy: bound 1e-4 m g d (absolute, over 2 s;
  // measured 1.6e-5).
  constexpr double kDriftTolerance = 1e-4 * kMgd;  // absolute [J]
  const Trajectory tr = Swing(kFlexibleE, 8, Span(2.0, 1e-2), Scheme(AlphaScheme::kNewmark, 1e-3));
  ASSERT_TRUE(tr.report.ok()) << tr.report.message;
  RecordProperty("drift_over_mgd", FormatNumber(EnergyDrift(tr) / kMgd));
  EXPECT_LT(EnergyDrift(tr), kDriftTolerance);
}

TEST(GeneralizedAlphaEnergy, NewmarkOnTheSteelPendulumStaysFinite) {
  // An independent implementation of the trapezoidal rule produced NaN within 2 s on this case
  // (undamped index-3 multipliers). This one (full Newton, scaled KKT matrix, predictor
  // qdd_{n+1} = qdd_n) completes the swing: every sample must be finite, and the energy is
  // kept to 1e-4 m g d (absolute; measured 9.8e-6). A failure would have to be a clean report.
  constexpr double kDriftTolerance = 1e-4 * kMgd;  // absolute [J]
  const Trajectory tr = Swing(kSteelE, 4, Span(2.0, 1e-2), Scheme(AlphaScheme::kNewmark, 1e-3));
  for (const Sample& s : tr.samples) ASSERT_TRUE(AllFinite(s)) << "t = " << s.t;
  ASSERT_TRUE(tr.report.ok()) << tr.report.message;
  RecordProperty("drift_over_mgd", FormatNumber(EnergyDrift(tr) / kMgd));
  EXPECT_LT(EnergyDrift(tr), kDriftTolerance);
}

// ---- Constraints ----

TEST(GeneralizedAlphaConstraints, HhtKeepsThePinAtRoundOffLevel) {
  // The spherical joint is linear in q, so every Newton update satisfies Phi = 0 up to the
  // round-off of the KKT solve (eps times |q| ~ 1 m and the matrix condition: ~1e-13 m). The
  // bound, absolute 1e-10 m, is 1e-4 of the Newton position tolerance rtol L_ref = 1e-6 m.
  constexpr double kPinTolerance = 1e-10;  // absolute [m]
  GeneralizedAlphaSettings settings = Scheme(AlphaScheme::kHht, 1e-3);
  settings.alpha = -0.2;
  const Trajectory tr = Swing(kSteelE, 4, Span(0.5, 1e-2), settings);
  ASSERT_TRUE(tr.report.ok()) << tr.report.message;
  double phi_max = 0.0;
  for (const Sample& s : tr.samples) phi_max = std::max(phi_max, s.phi_max);
  RecordProperty("phi_max", FormatNumber(phi_max));
  EXPECT_LT(phi_max, kPinTolerance);
  // Still the physical swing: the steel beam is close to the rigid angle at 0.5 s (0.03 rad
  // absolute is far above the ANCF and time-step errors, far below the angle of 1.5 rad).
  EXPECT_NEAR(ChordAngle(SampleAt(tr, 0.5).q, 4), kRigidAngleAtHalfSecond, 0.03);
}

TEST(GeneralizedAlphaConstraints, HhtWithZeroAlphaIsTheTrapezoidalRule) {
  // alpha = 0 gives gamma = 1/2, beta = 1/4 and no force averaging: the same arithmetic as
  // Newmark (1/4, 1/2), so the trajectories agree to round-off (absolute 1e-12 m).
  constexpr double kRoundOff = 1e-12;  // absolute [m]
  GeneralizedAlphaSettings hht = Scheme(AlphaScheme::kHht, 1e-3);
  hht.alpha = 0.0;
  const Trajectory a = Swing(kSteelE, 4, Span(0.1, 1e-2), hht);
  const Trajectory b = Swing(kSteelE, 4, Span(0.1, 1e-2), Scheme(AlphaScheme::kNewmark, 1e-3));
  ASSERT_TRUE(a.report.ok() && b.report.ok()) << a.report.message << " / " << b.report.message;
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_LT((a.samples[k].q - b.samples[k].q).cwiseAbs().maxCoeff(), kRoundOff) << "t = " << a.samples[k].t;
  }
}

// ---- Output and statistics ----

TEST(GeneralizedAlphaOutput, StepsLandOnOutputTimesAndStatisticsAddUp) {
  // dt = 3 ms does not divide the 10 ms output spacing: each interval takes 3 + 3 + 3 + 1 ms.
  const DynamicSettings dyn = Span(0.05, 1e-2);
  std::vector<double> streamed;
  GeneralizedAlphaSettings settings = Scheme(AlphaScheme::kGeneralizedAlpha, 3e-3);
  settings.newton = NewtonUpdate::kFull;
  const Trajectory tr = Swing(kSteelE, 4, dyn, settings, [&](const Sample& s) { streamed.push_back(s.t); });
  ASSERT_TRUE(tr.report.ok()) << tr.report.message;
  std::vector<double> expected{dyn.t0};
  const OutputTimes times(dyn);
  for (long k = 0; k < times.size(); ++k) expected.push_back(times[k]);
  ASSERT_EQ(tr.samples.size(), expected.size());
  ASSERT_EQ(streamed.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(tr.samples[k].t, expected[k]);
    EXPECT_EQ(streamed[k], expected[k]);
  }
  EXPECT_EQ(tr.t_reached, dyn.t_end);
  EXPECT_EQ(tr.stats.steps, 20);
  EXPECT_NEAR(tr.stats.last_step, 1e-3, 1e-12);  // the landing step [s], round-off of t
  EXPECT_EQ(tr.stats.last_order, 2);
  EXPECT_EQ(tr.stats.convergence_failures, 0);
  EXPECT_GE(tr.stats.newton_iterations, tr.stats.steps);
  // One matrix per iteration, one residual per iteration plus one at each accepted state.
  EXPECT_EQ(tr.stats.jacobian_evaluations, tr.stats.newton_iterations);
  EXPECT_EQ(tr.stats.residual_evaluations, tr.stats.newton_iterations + tr.stats.steps);
  EXPECT_EQ(tr.report.iterations, tr.stats.newton_iterations);
}

TEST(GeneralizedAlphaNewton, KeptMatricesGiveTheSameMotionWithFewerFactorizations) {
  // The steel pendulum over 0.3 s at dt = 1 ms with each Newton matrix update. All three stop
  // at a WRMS increment test of rtol = 1e-6, so their states agree to about rtol L_ref = 1e-6 m
  // per step; the bound 1e-5 m on the tip allows that error to accumulate over the run.
  constexpr double kSameMotion = 1e-5;  // [m]
  const DynamicSettings dyn = Span(0.3, 0.05);
  Trajectory runs[3];
  const NewtonUpdate updates[3] = {NewtonUpdate::kFull, NewtonUpdate::kPerStep, NewtonUpdate::kReuse};
  for (int i = 0; i < 3; ++i) {
    GeneralizedAlphaSettings settings = Scheme(AlphaScheme::kHht, 1e-3);
    settings.newton = updates[i];
    runs[i] = Swing(kSteelE, 4, dyn, settings);
    ASSERT_TRUE(runs[i].report.ok()) << ToString(updates[i]) << ": " << runs[i].report.message;
    EXPECT_EQ(runs[i].stats.steps, 300) << ToString(updates[i]);
  }
  const int tip = 4;
  for (int i = 1; i < 3; ++i) {
    EXPECT_LT((NodePosition(runs[i].samples.back().q, tip) - NodePosition(runs[0].samples.back().q, tip)).norm(),
              kSameMotion)
        << ToString(updates[i]);
  }
  // full: one matrix per iteration; per-step: one per step (more only on slow contraction);
  // reuse: fewer than one per step.
  EXPECT_EQ(runs[0].stats.jacobian_evaluations, runs[0].stats.newton_iterations);
  EXPECT_GE(runs[1].stats.jacobian_evaluations, runs[1].stats.steps);
  EXPECT_LT(runs[1].stats.jacobian_evaluations, runs[1].stats.newton_iterations);
  EXPECT_LT(runs[2].stats.jacobian_evaluations, runs[2].stats.steps);
}

TEST(GeneralizedAlphaNewton, KeptMatrixThatFailsIsRefreshedAndTheStepRetried) {
  // Full Newton needs 2 iterations per 1 ms step of the swinging steel pendulum (3 at the first);
  // with at most 3 iterations a kept (older) matrix often cannot finish a step (measured: 246 of
  // 300 steps). reuse then retries that step with Newton's method (counted as a convergence
  // failure) instead of failing the run.
  GeneralizedAlphaSettings settings = Scheme(AlphaScheme::kHht, 1e-3);
  settings.max_iterations = 3;
  settings.newton = NewtonUpdate::kFull;
  const Trajectory full = Swing(kSteelE, 4, Span(0.3, 0.05), settings);
  ASSERT_TRUE(full.report.ok()) << full.report.message;
  EXPECT_EQ(full.stats.convergence_failures, 0);
  settings.newton = NewtonUpdate::kReuse;
  const Trajectory reuse = Swing(kSteelE, 4, Span(0.3, 0.05), settings);
  ASSERT_TRUE(reuse.report.ok()) << reuse.report.message;
  EXPECT_GT(reuse.stats.convergence_failures, 0);
  EXPECT_LT((NodePosition(reuse.samples.back().q, 4) - NodePosition(full.samples.back().q, 4)).norm(), 1e-5);
}

TEST(GeneralizedAlphaNewton, UpdateNamesRoundTrip) {
  for (NewtonUpdate u : {NewtonUpdate::kFull, NewtonUpdate::kPerStep, NewtonUpdate::kReuse}) {
    EXPECT_EQ(ParseNewtonUpdate(ToString(u)), u);
  }
  try {
    ParseNewtonUpdate("sometimes");
    FAIL() << "accepted an unknown name";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(Contains(e.what(), "newton = 'sometimes': must be one of full, per-step, reuse")) << e.what();
  }
}

// ---- Failures ----

TEST(GeneralizedAlphaFailure, HopelessFirstStepEndsFailedWithTheReason) {
  // dt = 0.2 s is a fifth of the swing; 2 Newton iterations cannot converge.
  GeneralizedAlphaSettings settings = Scheme(AlphaScheme::kGeneralizedAlpha, 0.2);
  settings.max_iterations = 2;
  int streamed = 0;
  const Trajectory tr = Swing(kSteelE, 4, Span(1.0, 0.2), settings, [&](const Sample&) { ++streamed; });
  EXPECT_FALSE(tr.report.ok());
  EXPECT_EQ(tr.report.flag, "NEWTON_FAIL");
  EXPECT_EQ(tr.report.status, SolveReport::Status::kNoConvergence);
  EXPECT_TRUE(
      Contains(tr.report.message, "generalized-alpha Newton iteration did not converge at t = 0.2 s (step 0.2 s)"))
      << tr.report.message;
  EXPECT_TRUE(Contains(tr.report.message, "WRMS increment")) << tr.report.message;
  EXPECT_TRUE(Contains(tr.report.message, "after 2 iterations")) << tr.report.message;
  EXPECT_EQ(tr.t_reached, 0.0);
  ASSERT_EQ(tr.samples.size(), 1u);
  EXPECT_EQ(streamed, 1);
  EXPECT_TRUE(AllFinite(tr.samples.front()));
  // Two attempts: the default per-step matrix update, then its retry with Newton's method.
  EXPECT_EQ(settings.newton, NewtonUpdate::kPerStep);
  EXPECT_EQ(tr.stats.convergence_failures, 2);
}

TEST(GeneralizedAlphaFailure, LateFailureKeepsTheSamplesSoFar) {
  // Steps of 20 ms converge in 6 iterations at first and fail once the beam swings fast
  // (measured: at t = 0.24 s); every step is an output step, so the samples reach t_reached.
  GeneralizedAlphaSettings settings = Scheme(AlphaScheme::kGeneralizedAlpha, 0.02);
  settings.max_iterations = 6;
  settings.newton = NewtonUpdate::kFull;
  std::vector<double> streamed;
  const Trajectory tr = Swing(kSteelE, 4, Span(1.0, 0.02), settings, [&](const Sample& s) { streamed.push_back(s.t); });
  EXPECT_FALSE(tr.report.ok());
  EXPECT_EQ(tr.report.flag, "NEWTON_FAIL");
  EXPECT_EQ(tr.report.status, SolveReport::Status::kNoConvergence);
  EXPECT_TRUE(Contains(tr.report.message, "did not converge at t = ")) << tr.report.message;
  EXPECT_TRUE(Contains(tr.report.message, "(step 0.02 s)")) << tr.report.message;
  EXPECT_TRUE(Contains(tr.report.message, "after 6 iterations")) << tr.report.message;
  EXPECT_GT(tr.t_reached, 0.0);
  EXPECT_LT(tr.t_reached, 1.0);
  ASSERT_GT(tr.samples.size(), 1u);
  EXPECT_EQ(tr.samples.back().t, tr.t_reached);
  ASSERT_EQ(streamed.size(), tr.samples.size());
  for (std::size_t k = 0; k < streamed.size(); ++k) EXPECT_EQ(streamed[k], tr.samples[k].t);
  for (const Sample& s : tr.samples) EXPECT_TRUE(AllFinite(s)) << "t = " << s.t;
}

TEST(GeneralizedAlphaFailure, HalvingOnFailureRecovers) {
  // The same hopeless steps with automatic halving: the run completes with shorter steps.
  GeneralizedAlphaSettings settings = Scheme(AlphaScheme::kGeneralizedAlpha, 0.02);
  settings.max_iterations = 6;
  settings.halve_on_failure = true;
  const Trajectory tr = Swing(kSteelE, 4, Span(0.5, 0.02), settings);
  ASSERT_TRUE(tr.report.ok()) << tr.report.message;
  EXPECT_GT(tr.stats.convergence_failures, 0);
  EXPECT_EQ(tr.t_reached, 0.5);
  EXPECT_EQ(tr.samples.size(), 26u);
  // Still the pendulum (0.03 rad absolute as in HhtKeepsThePinAtRoundOffLevel).
  EXPECT_NEAR(ChordAngle(tr.samples.back().q, 4), kRigidAngleAtHalfSecond, 0.03);
}

TEST(GeneralizedAlphaFailure, WallTimeLimitEndsTheRun) {
  DynamicSettings dyn = Span(1.0, 1e-2);
  dyn.max_seconds = 1e-9;
  const Trajectory tr = Swing(kSteelE, 4, dyn, Scheme(AlphaScheme::kGeneralizedAlpha, 1e-3));
  EXPECT_FALSE(tr.report.ok());
  EXPECT_EQ(tr.report.flag, "MAX_SECONDS");
  EXPECT_EQ(tr.report.status, SolveReport::Status::kTimeLimit);
  EXPECT_TRUE(Contains(tr.report.message, "max_seconds = 1e-09 s")) << tr.report.message;
  EXPECT_LT(tr.t_reached, 1.0);
  EXPECT_GE(tr.samples.size(), 1u);
}

// ---- Settings ----

TEST(GeneralizedAlphaSettings, ValidateRejectsOutOfRangeValues) {
  EXPECT_NO_THROW(Validate(GeneralizedAlphaSettings{}));
  const auto with = [](auto change) {
    GeneralizedAlphaSettings s;
    change(s);
    return s;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double rho : {-0.1, 1.5, nan}) {
    EXPECT_THROW(Validate(with([&](GeneralizedAlphaSettings& s) { s.rho_inf = rho; })), std::invalid_argument) << rho;
  }
  for (double rho : {0.0, 1.0}) EXPECT_NO_THROW(Validate(with([&](GeneralizedAlphaSettings& s) { s.rho_inf = rho; })));
  for (double alpha : {-0.34, 0.1, nan}) {
    EXPECT_THROW(Validate(with([&](GeneralizedAlphaSettings& s) { s.alpha = alpha; })), std::invalid_argument) << alpha;
  }
  for (double alpha : {-1.0 / 3.0, 0.0}) {
    EXPECT_NO_THROW(Validate(with([&](GeneralizedAlphaSettings& s) { s.alpha = alpha; })));
  }
  for (double dt : {0.0, -1e-3, nan, inf}) {
    EXPECT_THROW(Validate(with([&](GeneralizedAlphaSettings& s) { s.dt = dt; })), std::invalid_argument) << dt;
  }
  EXPECT_THROW(Validate(with([](GeneralizedAlphaSettings& s) { s.beta = 0.0; })), std::invalid_argument);
  EXPECT_THROW(Validate(with([](GeneralizedAlphaSettings& s) { s.gamma = 0.4; })), std::invalid_argument);
  EXPECT_THROW(Validate(with([](GeneralizedAlphaSettings& s) { s.rtol = 0.0; })), std::invalid_argument);
  EXPECT_THROW(Validate(with([](GeneralizedAlphaSettings& s) { s.max_iterations = 0; })), std::invalid_argument);
  EXPECT_THROW(Validate(with([](GeneralizedAlphaSettings& s) { s.max_halvings = -1; })), std::invalid_argument);
  // The message names the setting and the value.
  try {
    Validate(with([](GeneralizedAlphaSettings& s) { s.rho_inf = 1.5; }));
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(Contains(e.what(), "rho_inf = 1.5")) << e.what();
  }
  // The integrator validates before it starts.
  EXPECT_THROW(Swing(kSteelE, 1, Span(0.1, 0.1), with([](GeneralizedAlphaSettings& s) { s.dt = -1.0; })),
               std::invalid_argument);
}

TEST(GeneralizedAlphaSettings, SchemeNamesRoundTripAndUnknownNamesThrow) {
  for (AlphaScheme scheme : {AlphaScheme::kNewmark, AlphaScheme::kHht, AlphaScheme::kGeneralizedAlpha}) {
    EXPECT_EQ(ParseAlphaScheme(ToString(scheme)), scheme);
  }
  EXPECT_EQ(ToString(AlphaScheme::kGeneralizedAlpha), "generalized-alpha");
  for (const char* name : {"Newmark", "hht-alpha", "alpha", ""}) {
    EXPECT_THROW(ParseAlphaScheme(name), std::invalid_argument) << name;
  }
  try {
    ParseAlphaScheme("bdf");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(Contains(e.what(), "'bdf'")) << e.what();
    EXPECT_TRUE(Contains(e.what(), "generalized-alpha")) << e.what();
  }
}

}  // namespace
}  // namespace ancf
