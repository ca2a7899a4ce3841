// What every dynamic analysis produces (docs/library.md, section 2): the state {t, q, v, a, lambda}, output
// samples with energies and constraint violations, integrator statistics and the report. Both
// integrators (IDA and generalized-alpha) fill the same Trajectory.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/assembly/assembly.hpp"
#include "engine/base/solve_report.hpp"
#include "engine/base/stop.hpp"

namespace ancf {

struct State {
  double t = 0.0;          // [s]
  Eigen::VectorXd q;       // coordinates [m, -]
  Eigen::VectorXd v;       // velocities [m/s, 1/s]
  Eigen::VectorXd a;       // accelerations [m/s^2, 1/s^2]
  Eigen::VectorXd lambda;  // multipliers (constraint forces) [N, N m]
};

struct Sample {
  double t = 0.0;
  Eigen::VectorXd q, v, lambda;
  double kinetic = 0.0;      // 1/2 v^T M v [J]
  double potential = 0.0;    // gravity potential -Q_g(t)^T q [J]
  double elastic = 0.0;      // strain energy U(q) [J]
  double total = 0.0;        // kinetic + potential + elastic [J]
  double phi_max = 0.0;      // max |Phi| [m or -]
  double phi_dot_max = 0.0;  // max |Phi_q v + Phi_t| [m/s or 1/s]
};

struct IntegratorStats {
  long steps = 0;
  long residual_evaluations = 0;
  long jacobian_evaluations = 0;
  long newton_iterations = 0;
  long error_test_failures = 0;
  long convergence_failures = 0;
  double last_step = 0.0;  // [s]
  int last_order = 0;      // BDF order (IDA); 2 for generalized-alpha
};

// How the consistent start changed the given initial values: the largest move of a node's
// position [m] (assembly) and the largest change of a position's velocity [m/s] (the
// mass-metric projection onto Phi_q v = -Phi_t).
struct StartCorrection {
  double position_move = 0.0;
  double velocity_change = 0.0;
};

// Everything a run needs to continue from a step boundary (docs/reliability.md, section 4.4):
// the time and the state there, the index of the next output time, the samples produced and
// the statistics so far, and the built-in stepper's recursion (its accelerations and nominal
// step), with which it continues bitwise as if it had not stopped. IDA restarts from
// (t, q, v) alone: its history (order, step size) begins anew, so a resumed IDA run agrees with
// an uninterrupted one to its tolerance only.
struct RunState {
  double t = 0.0;         // [s]
  long next_output = 0;   // index into OutputTimes of the next output time
  long sample_count = 0;  // samples produced up to t (the start included)
  Eigen::VectorXd q, v, lambda;
  Eigen::VectorXd qdd, a;  // built-in stepper: the physical and the algorithmic accelerations
  double h_run = 0.0;      // built-in stepper: the nominal step [s]
  int successes = 0;       // built-in stepper: successful steps since the last step change
  IntegratorStats stats;
  StartCorrection start;
};

struct Trajectory {
  StartCorrection start;
  // At t0 and each output time reached: all of them, or only the last one when the settings do
  // not keep samples.
  std::vector<Sample> samples;
  long sample_count = 0;  // samples produced (passed to on_sample)
  IntegratorStats stats;
  SolveReport report;
  double t_reached = 0.0;  // last time with a valid state [s]
  // Where the run ended (its last step boundary; IDA: its last output time): what a checkpoint
  // holds to continue it.
  RunState end;

  // Adds s (keeping only it unless keep_all) and passes it to on_sample.
  void Add(Sample s, bool keep_all, const std::function<void(const Sample&)>& on_sample);
};

// Called with each sample as soon as it exists (progress, streaming output); may be empty.
using SampleCallback = std::function<void(const Sample&)>;

// Common settings of a dynamic analysis.
struct DynamicSettings {
  double t0 = 0.0;          // [s]
  double t_end = 1.0;       // [s], > t0
  double output_dt = 0.01;  // spacing of the output samples [s], > 0
  Eigen::VectorXd q0;       // initial coordinates (empty: the model's reference)
  Eigen::VectorXd v0;       // initial velocities (empty: at rest)
  // A start that violates a constraint by more than kStartTolerance: move it to the nearest
  // consistent configuration (true) or reject it as bad input (false).
  bool assemble = false;
  // Bounds of the run, both enforced by both integrators: the wall time [s] (default none),
  // counted from started (default: the integrator's own start; an executable gives its own
  // start so that the model build counts) and checked between steps with the stop request
  // (engine/base/stop.hpp), and the number of time steps over the whole run [-] (default 1e7).
  // Reaching one ends the run as a failure (flags MAX_SECONDS, INTERRUPTED; MAX_STEPS,
  // IDA_TOO_MUCH_WORK for IDA) with the samples so far kept.
  double max_seconds = std::numeric_limits<double>::infinity();
  Clock::time_point started{};
  long max_steps = 10000000;
  // Whether the Trajectory keeps every sample (true) or only the last one (false: a long run
  // whose samples go to on_sample as they come, written by the caller, holds no history).
  bool keep_samples = true;
  // Continue from this state of the same model and settings instead of starting at t0
  // (nullptr: start at t0); its samples up to resume->t are not produced again.
  const RunState* resume = nullptr;
  // Called with the run's state between steps every checkpoint_every seconds [s] of wall time
  // (infinite: never), to write a checkpoint.
  double checkpoint_every = std::numeric_limits<double>::infinity();
  std::function<void(const RunState&)> on_checkpoint;
  // The integrator's history in words, one line per event (empty: none): the built-in stepper
  // each step (its size, Newton iterations and residual) and each failed attempt, IDA each
  // output time (its steps, order, step size and Newton iterations so far).
  std::function<void(const std::string&)> log;
};

// Throws InvalidParameter naming a setting out of range, and std::invalid_argument when q0 or v0
// is given without num_q finite values (num_q < 0: their sizes are not checked).
void Validate(const DynamicSettings& settings, int num_q = -1);

// The output times t0 + k output_dt (k = 1, 2, ...) below t_end, then t_end itself (the last
// interval may be short; a time closer than 1e-6 output_dt to t_end is merged with it),
// computed one by one: none is stored.
class OutputTimes {
 public:
  explicit OutputTimes(const DynamicSettings& settings);
  long size() const { return count_; }
  double operator[](long k) const { return k + 1 < count_ ? t0_ + static_cast<double>(k + 1) * dt_ : t_end_; }

 private:
  double t0_, t_end_, dt_;
  long count_;
};

// At most this many output times per run (docs/reliability.md, section 3): each is a sample, a
// CSV row and a VTK frame, and a CSV of that many rows is already far larger than anyone reads.
inline constexpr long kMaxOutputTimes = 10'000'000;
// A step or output interval must span this many units in the last place of the largest |t| of
// the run, so that t0 + k dt advances t with a relative round-off of at most 1e-3 per step.
inline constexpr double kTimeResolutionUlps = 1024.0;
// Throws InvalidParameter(key) when dt [s] is below that resolution over [t0, t_end].
void RequireResolvable(const DynamicSettings& settings, double dt, const std::string& key);

// The periodic checkpoints of a run (DynamicSettings::on_checkpoint every checkpoint_every
// seconds of wall time, counted from the construction): Offer(state) between steps passes
// state() to the callback when one is due (state is called only then).
class CheckpointTimer {
 public:
  explicit CheckpointTimer(const DynamicSettings& settings) : settings_(settings), last_(Clock::now()) {}
  template <class StateFn>
  void Offer(const StateFn& state) {
    if (!settings_.on_checkpoint ||
        std::chrono::duration<double>(Clock::now() - last_).count() < settings_.checkpoint_every) {
      return;
    }
    settings_.on_checkpoint(state());
    last_ = Clock::now();
  }

 private:
  const DynamicSettings& settings_;
  Clock::time_point last_;
};

// Throws std::invalid_argument when state does not fit a model of n coordinates and m
// multipliers (a checkpoint of another model) or the run of settings (a time outside
// [t0, t_end], an output index beyond its output times, no sample, a step that is not positive).
void RequireResumable(const RunState& state, const DynamicSettings& settings, int n, int m);

// Sample of (t, q, v, lambda) with energies and constraint violations.
Sample MakeSample(const Assembly& assembly, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                  const Eigen::VectorXd& lambda);

}  // namespace ancf
