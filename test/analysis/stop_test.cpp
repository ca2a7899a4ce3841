// Stopping a run (engine/base/stop.hpp) in every solver: a stop request ends statics, IDA,
// generalized-alpha and the modal analysis as "interrupted" (flag INTERRUPTED) with what they
// computed so far; a wall-time limit counts from the start the caller gives, so that time spent
// before the solver (an executable's model build) counts. Also the output times generated one by
// one and a trajectory that keeps only its last sample.
#include "engine/analysis/analysis.hpp"

#include <algorithm>
#include <csignal>
#include <vector>

#include <gtest/gtest.h>

#include "constraints/clamp.hpp"
#include "test/support/pendulum_fixture.hpp"

namespace ancf {
namespace {

// A clamped 4-element steel cantilever under a tip force.
Model Cantilever() {
  Model model;
  TaperedBeamSpec spec;
  spec.elements = 4;
  model.AddTaperedBeam(spec);
  model.AddConstraint(MakeClamp(0, model.node_reference(0)));
  model.AddNodalForce({4, Vec3(0.0, -100.0, 0.0), {}});
  return model;
}

Analysis Dynamic(Integrator integrator) {
  Analysis a;
  a.type = AnalysisType::kDynamic;
  a.integrator = integrator;
  a.dynamic.t_end = 0.2;
  a.dynamic.output_dt = 0.01;
  a.alpha.dt = 1e-3;
  return a;
}

// A stop requested for the test, cleared again whatever the outcome.
struct StopGuard {
  explicit StopGuard(int signal) { RequestStop(signal); }
  ~StopGuard() { ClearStopRequest(); }
};

TEST(StopRequest, EverySolverEndsInterruptedWithWhatItHas) {
  const Model cantilever = Cantilever();
  const Assembly statics_assembly(cantilever);
  const Model pendulum = test::Pendulum(2.1e11, 4);
  const Assembly pendulum_assembly(pendulum);
  const StopGuard stop(SIGINT);
  {
    Analysis a;
    a.type = AnalysisType::kStatic;
    const AnalysisResult r = RunAnalysis(statics_assembly, a);
    EXPECT_EQ(r.report().status, SolveReport::Status::kInterrupted);
    EXPECT_EQ(r.report().flag, "INTERRUPTED");
    EXPECT_EQ(r.report().message, "statics stopped at load factor 0: interrupted by SIGINT after 0 load-step attempts");
    EXPECT_EQ(r.statics.q, cantilever.reference());  // the start, the last state reached
  }
  for (Integrator integrator : {Integrator::kIda, Integrator::kGeneralizedAlpha}) {
    const AnalysisResult r = RunAnalysis(pendulum_assembly, Dynamic(integrator));
    EXPECT_EQ(r.report().status, SolveReport::Status::kInterrupted) << ToString(integrator);
    EXPECT_EQ(r.report().flag, "INTERRUPTED");
    EXPECT_NE(r.report().message.find("interrupted by SIGINT"), std::string::npos) << r.report().message;
    ASSERT_EQ(r.trajectory.samples.size(), 1u);  // the start
    EXPECT_EQ(r.trajectory.t_reached, 0.0);
  }
  {
    Analysis a;
    a.type = AnalysisType::kModal;
    const AnalysisResult r = RunAnalysis(statics_assembly, a);
    EXPECT_EQ(r.report().status, SolveReport::Status::kInterrupted);
    EXPECT_EQ(r.report().message, "modal analysis not begun: interrupted by SIGINT");
    EXPECT_TRUE(r.modes.modes.empty());
  }
}

TEST(StopRequest, TheFirstRequestIsKeptUntilCleared) {
  {
    const StopGuard stop(SIGTERM);
    RequestStop(SIGINT);
    EXPECT_EQ(StopRequested(), SIGTERM);
    EXPECT_EQ(Deadline().Describe(StopCause::kInterrupted), "interrupted by SIGTERM");
  }
  EXPECT_EQ(StopRequested(), 0);
  EXPECT_EQ(Deadline().Check(), StopCause::kNone);
}

TEST(WallTimeLimit, CountsFromTheGivenStart) {
  // A limit of 1 h that began 2 h ago is used up before the first step of any solver.
  const Clock::time_point two_hours_ago = Clock::now() - std::chrono::hours(2);
  const Model cantilever = Cantilever();
  const Assembly statics_assembly(cantilever);
  Analysis s;
  s.type = AnalysisType::kStatic;
  s.statics.max_seconds = 3600.0;
  s.statics.started = two_hours_ago;
  const AnalysisResult rs = RunAnalysis(statics_assembly, s);
  EXPECT_EQ(rs.report().flag, "MAX_SECONDS");
  EXPECT_EQ(rs.report().status, SolveReport::Status::kTimeLimit);
  EXPECT_EQ(rs.statics.load_factor, 0.0);
  const Model pendulum = test::Pendulum(2.1e11, 4);
  const Assembly pendulum_assembly(pendulum);
  for (Integrator integrator : {Integrator::kIda, Integrator::kHht}) {
    Analysis a = Dynamic(integrator);
    a.dynamic.max_seconds = 3600.0;
    a.dynamic.started = two_hours_ago;
    const AnalysisResult r = RunAnalysis(pendulum_assembly, a);
    EXPECT_EQ(r.report().flag, "MAX_SECONDS") << ToString(integrator);
    EXPECT_NE(r.report().message.find("wall-time limit max_seconds = 3600 s reached"), std::string::npos)
        << r.report().message;
    EXPECT_EQ(r.trajectory.t_reached, 0.0);
  }
  // Without a given start the limit counts from the solver's own: the same run succeeds.
  Analysis fresh = Dynamic(Integrator::kHht);
  fresh.dynamic.max_seconds = 3600.0;
  EXPECT_TRUE(RunAnalysis(pendulum_assembly, fresh).report().ok());
}

TEST(OutputTimes, AreTheStepsOfOutputDtUpToTEndMergingASliver) {
  // Brute force: t0 + k dt while below t_end - 1e-6 dt, then t_end.
  struct Case {
    double t0, t_end, dt;
  };
  for (const Case& c : std::vector<Case>{{0.0, 1.0, 0.01},
                                         {0.0, 1.0, 0.3},
                                         {0.0, 1.0, 1.0},
                                         {0.0, 1.0, 2.0},
                                         {0.5, 0.8, 0.1},
                                         {-3.0, 7.0, 0.7},
                                         {0.0, 1.0, 1.0 / 3.0},
                                         {0.0, 1.0 + 1e-9, 0.1},
                                         {1e3, 1e3 + 1.0, 1e-3},
                                         {0.0, 2.0, 0.2}}) {
    DynamicSettings s;
    s.t0 = c.t0;
    s.t_end = c.t_end;
    s.output_dt = c.dt;
    std::vector<double> expected;
    for (long k = 1; c.t0 + static_cast<double>(k) * c.dt < c.t_end - 1e-6 * c.dt; ++k) {
      expected.push_back(c.t0 + static_cast<double>(k) * c.dt);
    }
    expected.push_back(c.t_end);
    const OutputTimes times(s);
    ASSERT_EQ(times.size(), static_cast<long>(expected.size())) << c.t0 << " " << c.t_end << " " << c.dt;
    for (long k = 0; k < times.size(); ++k) EXPECT_EQ(times[k], expected[static_cast<std::size_t>(k)]);
  }
}

TEST(OutputTimes, TheLimitIsCheckedBeforeAnyTimeExists) {
  // 1e18 output times: refused at once (no time is ever stored, so nothing is allocated).
  DynamicSettings s;
  s.t_end = 1e9;
  s.output_dt = 1e-9;
  EXPECT_THROW(Validate(s), InvalidParameter);
  DynamicSettings at_limit;
  at_limit.t_end = static_cast<double>(kMaxOutputTimes);
  at_limit.output_dt = 1.0;
  EXPECT_NO_THROW(Validate(at_limit));
  EXPECT_EQ(OutputTimes(at_limit).size(), kMaxOutputTimes);
}

TEST(Trajectory, WithoutKeepingSamplesHoldsOnlyTheLastAndCountsThemAll) {
  const Model pendulum = test::Pendulum(2.1e11, 4);
  const Assembly assembly(pendulum);
  for (Integrator integrator : {Integrator::kIda, Integrator::kGeneralizedAlpha}) {
    Analysis kept = Dynamic(integrator);
    Analysis streamed = kept;
    streamed.dynamic.keep_samples = false;
    std::vector<double> times;
    const AnalysisResult all = RunAnalysis(assembly, kept);
    const AnalysisResult last = RunAnalysis(assembly, streamed, [&](const Sample& s) { times.push_back(s.t); });
    ASSERT_TRUE(all.report().ok() && last.report().ok()) << ToString(integrator);
    ASSERT_EQ(all.trajectory.samples.size(), 21u);
    EXPECT_EQ(all.trajectory.sample_count, 21);
    EXPECT_EQ(last.trajectory.sample_count, 21);
    ASSERT_EQ(last.trajectory.samples.size(), 1u);
    EXPECT_EQ(last.trajectory.samples.back().q, all.trajectory.samples.back().q);
    ASSERT_EQ(times.size(), 21u);
    for (std::size_t k = 0; k < times.size(); ++k) EXPECT_EQ(times[k], all.trajectory.samples[k].t);
  }
}

}  // namespace
}  // namespace ancf

namespace ancf {
namespace {

// ---- Resuming a stopped run ----

// The samples of the full run from index first on, against those of a resumed run.
void ExpectSameSamples(const std::vector<Sample>& full, std::size_t first, const std::vector<Sample>& resumed) {
  ASSERT_EQ(full.size(), first + resumed.size());
  for (std::size_t k = 0; k < resumed.size(); ++k) {
    EXPECT_EQ(resumed[k].t, full[first + k].t) << k;
    EXPECT_EQ(resumed[k].q, full[first + k].q) << k;  // bitwise
    EXPECT_EQ(resumed[k].v, full[first + k].v) << k;
    EXPECT_EQ(resumed[k].lambda, full[first + k].lambda) << k;
  }
}

TEST(Resume, TheBuiltInStepperContinuesBitwiseFromWhereItStopped) {
  const Model pendulum = test::Pendulum(2.1e11, 4);
  const Assembly assembly(pendulum);
  for (Integrator integrator : {Integrator::kGeneralizedAlpha, Integrator::kHht, Integrator::kNewmark}) {
    Analysis a = Dynamic(integrator);
    a.alpha.dt = 3e-3;  // not dividing output_dt: landing steps and the nominal step both matter
    const AnalysisResult full = RunAnalysis(assembly, a);
    ASSERT_TRUE(full.report().ok()) << full.report().message;
    // Stopped mid-interval by the step bound, then continued.
    Analysis first = a;
    first.dynamic.max_steps = 23;
    const AnalysisResult stopped = RunAnalysis(assembly, first);
    ASSERT_EQ(stopped.report().flag, "MAX_STEPS");
    const RunState end = stopped.trajectory.end;
    EXPECT_GT(end.t, stopped.trajectory.samples.back().t);  // between output times
    Analysis second = a;
    second.dynamic.resume = &end;
    const AnalysisResult resumed = RunAnalysis(assembly, second);
    ASSERT_TRUE(resumed.report().ok()) << resumed.report().message;
    ExpectSameSamples(full.trajectory.samples, stopped.trajectory.samples.size(), resumed.trajectory.samples);
    EXPECT_EQ(resumed.trajectory.stats.steps, full.trajectory.stats.steps);
    EXPECT_EQ(resumed.trajectory.stats.newton_iterations, full.trajectory.stats.newton_iterations);
    EXPECT_EQ(resumed.trajectory.sample_count, full.trajectory.sample_count);
  }
}

TEST(Resume, ACheckpointTakenDuringTheRunContinuesIt) {
  const Model pendulum = test::Pendulum(2.1e11, 4);
  const Assembly assembly(pendulum);
  Analysis a = Dynamic(Integrator::kHht);
  std::vector<RunState> checkpoints;
  a.dynamic.checkpoint_every = 0.0;  // at every step
  a.dynamic.on_checkpoint = [&](const RunState& s) { checkpoints.push_back(s); };
  const AnalysisResult full = RunAnalysis(assembly, a);
  ASSERT_TRUE(full.report().ok());
  ASSERT_EQ(checkpoints.size(), static_cast<std::size_t>(full.trajectory.stats.steps));
  const RunState& middle = checkpoints[117];
  Analysis again = Dynamic(Integrator::kHht);
  again.dynamic.resume = &middle;
  const AnalysisResult resumed = RunAnalysis(assembly, again);
  ASSERT_TRUE(resumed.report().ok());
  ExpectSameSamples(full.trajectory.samples, static_cast<std::size_t>(middle.sample_count), resumed.trajectory.samples);
}

TEST(Resume, IdaRestartsItsHistoryAndAgreesToItsTolerance) {
  const Model pendulum = test::Pendulum(2.1e11, 4);
  const Assembly assembly(pendulum);
  const Analysis a = Dynamic(Integrator::kIda);
  const AnalysisResult full = RunAnalysis(assembly, a);
  ASSERT_TRUE(full.report().ok());
  Analysis first = a;
  first.dynamic.max_steps = 300;
  const AnalysisResult stopped = RunAnalysis(assembly, first);
  ASSERT_EQ(stopped.report().flag, "IDA_TOO_MUCH_WORK");
  const RunState end = stopped.trajectory.end;
  EXPECT_EQ(end.t, stopped.trajectory.samples.back().t);  // IDA ends at its last output time
  Analysis second = a;
  second.dynamic.resume = &end;
  const AnalysisResult resumed = RunAnalysis(assembly, second);
  ASSERT_TRUE(resumed.report().ok()) << resumed.report().message;
  ASSERT_EQ(static_cast<std::size_t>(end.sample_count) + resumed.trajectory.samples.size(),
            full.trajectory.samples.size());
  // Against a reference at rtol 1e-8, the restarted run's error at t_end is of the order of
  // IDA's own global error at rtol 1e-6. On this stiff, undamped steel pendulum that error is
  // set by round-off: uninterrupted runs whose start differs by kStartPerturbation in one
  // coordinate end with errors from 8e-5 to 5e-3 m (so do the kernel copies of one CPU), so the
  // restarted run is held to twice the largest error of the uninterrupted run and of
  // kPerturbedRuns perturbed ones, not to twice one sample of that spread.
  constexpr double kStartPerturbation = 1e-13;  // [m] a few hundred eps of the 1 m beam
  constexpr int kPerturbedRuns = 4;
  Analysis tight = a;
  tight.ida.rtol = 1e-8;
  const Eigen::VectorXd q_ref = RunAnalysis(assembly, tight).trajectory.samples.back().q;
  double error_full = (full.trajectory.samples.back().q - q_ref).cwiseAbs().maxCoeff();
  for (int k = 1; k <= kPerturbedRuns; ++k) {
    Analysis perturbed = a;
    perturbed.dynamic.q0 = pendulum.reference();
    perturbed.dynamic.q0(13) += k * kStartPerturbation;  // node 1, position y
    const AnalysisResult run = RunAnalysis(assembly, perturbed);
    ASSERT_TRUE(run.report().ok()) << run.report().message;
    error_full = std::max(error_full, (run.trajectory.samples.back().q - q_ref).cwiseAbs().maxCoeff());
  }
  const double error_resumed = (resumed.trajectory.samples.back().q - q_ref).cwiseAbs().maxCoeff();
  EXPECT_LT(error_resumed, 2.0 * error_full);
  EXPECT_GE(resumed.trajectory.stats.steps, 300);
}

TEST(Resume, AStateOfAnotherModelIsRefused) {
  const Model pendulum = test::Pendulum(2.1e11, 4);
  const Assembly assembly(pendulum);
  const Model larger = test::Pendulum(2.1e11, 6);
  const Assembly other(larger);
  const AnalysisResult run = RunAnalysis(other, Dynamic(Integrator::kHht));
  Analysis a = Dynamic(Integrator::kHht);
  a.dynamic.resume = &run.trajectory.end;
  EXPECT_THROW(RunAnalysis(assembly, a), std::invalid_argument);
}

}  // namespace
}  // namespace ancf
