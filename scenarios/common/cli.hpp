// The shared command-line vocabulary of every executable (docs/scenarios.md, section 1): option names, units in
// the help text, vector syntax "x,y,z", exit codes (0 success, 2 bad input, 3 solver failure),
// and JSON output to a file (written atomically) or to stdout ("-").
#pragma once

#include <functional>
#include <initializer_list>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "engine/analysis/analysis.hpp"
#include "engine/base/format.hpp"
#include "engine/base/types.hpp"
#include "engine/dynamics/trajectory.hpp"
#include "engine/element/material.hpp"
#include "engine/element/quadrature.hpp"
#include "engine/element/shape_functions.hpp"
#include "engine/io/checkpoint.hpp"
#include "engine/io/output_file.hpp"
#include "engine/modal/modal.hpp"
#include "engine/model/model.hpp"

namespace ancf::cli {

inline constexpr int kExitSuccess = 0;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitSolverFailure = 3;

// A CLI::App with --version and the project's help formatting.
void Configure(CLI::App& app);

// Parse argv and run body. Help and version exit 0; a parse error or a std::invalid_argument
// from body prints one line "<app>: error: <message>" on stderr and returns kExitBadInput; an
// OutputError prints "<app>: output failure: ..." and any other std::exception "<app>: solver
// failure: ...", both returning kExitSolverFailure after writing the failure summary (see
// SetFailureSummary). SIGINT and SIGTERM request a stop (engine/base/stop.hpp): the solvers end
// their run at the next step, the executable writes what it has, and Run returns 128 + the
// signal (130, 143); a second signal ends the process at once (removing a temporary file being
// written).
int Run(CLI::App& app, int argc, char** argv, const std::function<int()>& body);
// When Run began (before parsing): the start of every wall-time limit (--max-seconds), so that
// the model build counts too.
Clock::time_point Started();
// The summary that Run writes when body ends by an exception after this call: base (what the
// summary knows before the run: scenario, input) with status "failed", the reason and a flag
// (OUTPUT_FAILED, OUT_OF_MEMORY or SOLVER_ERROR), to path ("" none) as option. WriteJson to
// that path, successful or not, cancels it.
void SetFailureSummary(const std::string& path, const std::string& option, const nlohmann::json& base);
// Writes the failure summary, if one is pending, with reason and flag (a failure to write it is
// reported on stderr as "<app>: output failure: ...").
void WriteFailureSummary(const std::string& app, const std::string& reason, const std::string& flag);
// The reason and flag of a run ended by exception e: "output failure: ..." OUTPUT_FAILED (an
// OutputError), "out of memory (...)" OUT_OF_MEMORY (std::bad_alloc), or "solver failure: ..."
// SOLVER_ERROR (anything else).
struct Failure {
  std::string reason, flag;
};
Failure FailureOf(const std::exception& e);

// "--name [unit] text (default value)" for a double; a text with its own "(default ...)" (a
// derived default, in words) shows that one only.
CLI::Option* AddNumber(CLI::App& app, const std::string& name, double& value, const std::string& unit,
                       const std::string& text);
// A 3-vector given as "x,y,z".
CLI::Option* AddVector3(CLI::App& app, const std::string& name, Vec3& value, const std::string& unit,
                        const std::string& text);
// --taper I|II|II-consistent.
CLI::Option* AddTaper(CLI::App& app, Taper& taper);
// --formulation continuum|enhanced.
CLI::Option* AddFormulation(CLI::App& app, Formulation& formulation);
// --a0 --a1 --b0 --b1 [m].
void AddSection(CLI::App& app, Section& section);
// --E [Pa], --nu [-], --rho [kg/m3], and --damping [s] when with_damping.
void AddMaterial(CLI::App& app, Material& material, bool with_damping);
// --quadrature nx,ny,nz.
CLI::Option* AddQuadrature(CLI::App& app, Quadrature& quadrature);

// --quiet (no progress), --progress (progress as log lines) and --verbose (solver history and
// statistics on stderr).
struct Verbosity {
  bool quiet = false;
  bool log_progress = false;
  bool verbose = false;
  // A progress line rewritten in place on stderr: when it is a terminal and not --quiet or
  // --progress.
  bool progress() const;
};
void AddVerbosity(CLI::App& app, Verbosity& verbosity);

// Progress on stderr with the elapsed time and the ETA, "<app>: 42 %  t = 0.84 s  elapsed 1.2 s
// ETA 1.6 s": one line rewritten in place on a terminal (at most ten times a second), or with
// --progress one line per percent (for a log); nothing otherwise. The terminal line is cleared
// by Finish or the destructor.
class Progress {
 public:
  Progress(std::string app, const Verbosity& verbosity);
  ~Progress() { Finish(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  // fraction of the work done, in [0, 1], and where it is in words ("t = 0.84 s", "3/6 runs").
  void Update(double fraction, const std::string& where);
  // The fraction done before this process began (a resumed run): the ETA counts from it.
  void StartAt(double fraction) { start_fraction_ = fraction; }
  void Finish();

 private:
  std::string app_;
  bool terminal_, log_;
  int last_percent_ = -1;
  double start_fraction_ = 0.0;
  bool shown_ = false;
  Clock::time_point start_, last_shown_;
};

// The bounds of every solver run, one vocabulary for all executables (docs/reliability.md, section 3):
// --max-steps N (>= 1), --max-seconds s (> 0, default none), --max-iterations N (>= 1). text says
// what is counted; the defaults shown are those of value. A bound reached ends the run as a
// solver failure (exit 3) with its results so far.
CLI::Option* AddMaxSteps(CLI::App& app, long& value, const std::string& text);
CLI::Option* AddMaxSeconds(CLI::App& app, double& value);
CLI::Option* AddMaxIterations(CLI::App& app, int& value, const std::string& text);

// Every output of a run, checked before any work so that a bad one is bad input (exit 2) and
// never costs a run (engine/io/output_file.hpp): the files as (option, path), "" for none, each
// writable (a FIFO or a folder refused, a regular file's folder able to take its temporary),
// no two on one file; and the VTK folder (when not empty) created and writable. Leaves no file
// behind (but the VTK folder).
void CheckOutputs(const std::vector<std::pair<std::string, std::string>>& files, const std::string& vtk_dir = "",
                  const std::string& vtk_option = "--vtk");

// The time options of the dynamic scenarios: --t-end, --dt (the built-in stepper's), --output-dt,
// --rtol (IDA's) and --newton-tol (the built-in stepper's rtol), into a.
void AddTimeOptions(CLI::App& app, Analysis& a);
// One warning line on stderr, "<app>: warning: --a, --b do not apply <why> and are ignored",
// naming those of options (the app's own) that were given; nothing when none was.
void WarnIgnored(const CLI::App& app, const std::vector<std::string>& options, const std::string& why);
// The same for the integrator options a's integrator ignores: IDA's (--rtol, --atol, --min-step,
// --max-order, --linear-solver) with the built-in stepper and the stepper's (--dt, --newton-tol,
// --newton, --rho-inf, --alpha) with IDA; --rho-inf but with generalized-alpha, --alpha but with
// hht. Their values are still validated (Validate(Analysis) checks every integrator's settings).
void WarnIgnoredIntegratorOptions(const CLI::App& app, const Analysis& a);
// One warning line on stderr when the built-in stepper's step (named dt) does not divide the
// output interval (named output_dt): every interval then ends with a shorter step, so the run
// takes more steps than the interval over dt; or when it exceeds the interval: every step is
// then shortened to it.
void WarnStepGrid(const std::string& app, const Analysis& a, const std::string& dt, const std::string& output_dt);
// The bounds of a sequence of static runs: --load-steps, --max-iterations (per load step),
// --max-steps (load-step attempts per run) and --max-seconds (all runs together), into statics.
void AddRunsOptions(CLI::App& app, StaticSettings& statics);
// Throws std::invalid_argument naming --dt and --t-end when the built-in stepper's step exceeds
// the run (the engine's Validate names the model-file keys).
void CheckStepFitsRun(const Analysis& a);

// The integrator statistics as the JSON object "stats" of the dynamic summaries (pendulum,
// ancfdae run), those the integrator has: steps, residual_evaluations, jacobian_evaluations,
// newton_iterations, convergence_failures, last_step [s], and for IDA error_test_failures and
// last_order (its BDF order).
nlohmann::json StatsJson(const IntegratorStats& stats, Integrator integrator);
// The same in words, one line "<app>: <integrator>: 500 steps, ..." (--verbose).
std::string StatsLine(const std::string& app, Integrator integrator, const IntegratorStats& stats);
// A history log (DynamicSettings::log) printing each line as "<app>: <line>" on stderr.
std::function<void(const std::string&)> StderrLog(const std::string& app);

// The meshes of a scenario that runs one beam at several element counts: at least one count,
// each beam valid (Validate(TaperedBeamSpec)); throws std::invalid_argument otherwise.
void ValidateMeshes(const TaperedBeamSpec& beam, const std::vector<int>& elements);
// The failure of a run sequence stopped before its next run, done of total runs being done: its
// wall-time limit used up (status time limit, flag MAX_SECONDS) or a stop request
// (interrupted, INTERRUPTED); nothing otherwise.
std::optional<SolveReport> RunsStopped(const Deadline& deadline, std::size_t done, std::size_t total);
// A sequence of total static runs sharing one wall-time limit, statics.max_seconds from
// statics.started: run(k, settings) solves case k within that limit and returns its report;
// after(k, failure) follows each run with the first failure so far (its CSV row, the JSON with
// status "running", progress). An interrupted run ends the sequence. Returns the first failure,
// its message prefixed by label(k) + ": ", or the stop before a run (RunsStopped); nothing when
// all succeed.
std::optional<SolveReport> RunSequence(
    std::size_t total, const StaticSettings& statics,
    const std::function<SolveReport(std::size_t, const StaticSettings&)>& run,
    const std::function<std::string(std::size_t)>& label,
    const std::function<void(std::size_t, const std::optional<SolveReport>&)>& after);
// A dynamic run's part of its summary: input's rtol (IDA) or dt (the built-in stepper), stats
// with wall_seconds [s], and the outcome (SetOutcome). And its two lines on out, "  status: <word>"
// (with the reason in parentheses when not success) and "  steps ..., Newton iterations ..., wall time ... s" (leaving
// out's precision at 3).
void AddDynamicRunJson(nlohmann::json& j, const Analysis& a, const Trajectory& traj, double wall);
void PrintDynamicRun(std::ostream& out, const Trajectory& traj, double wall);
// The summary's status, reason and flag: of one run (status success or failed, the reason and
// the solver's flag; the flag also on success), or of a sequence with its status (running,
// success, failed) and first failure (reason and flag only when failed).
// A run's status word: success, interrupted (a stop request ended it) or failed.
std::string StatusWord(const SolveReport& report);
void SetOutcome(nlohmann::json& j, const SolveReport& report);
void SetOutcome(nlohmann::json& j, const std::string& status, const std::optional<SolveReport>& failure);

// The beam part of a summary's "input": taper, formulation, length [m], a0, a1, b0, b1 [m], E [Pa],
// nu, rho [kg/m3], and damping [s] when with_damping.
nlohmann::json BeamInputJson(Taper taper, Formulation formulation, double length, const Section& section,
                             const Material& material, bool with_damping);

// A mode as the JSON of the modal summaries (modal, ancfdae run): index, kind, frequency_hz [Hz],
// omega_rad_s [rad/s] (both negative for an unstable mode), growth_rate [1/s] (0 unless
// unstable), energy_split {axial, bending_y, bending_z, torsion}.
nlohmann::json ModeJson(const Mode& mode);
// Whether one of the outputs is standard output ("-"): the human summary is then not printed,
// so that stdout carries that file alone.
bool StdoutTaken(std::initializer_list<std::string_view> paths);
// One warning line on stderr, "<executable>: warning: ...", when some modes are unstable
// (omega^2 < 0: the configuration is past a stability limit); nothing otherwise.
void WarnUnstable(const std::string& executable, const std::vector<Mode>& modes);

// --checkpoint FILE (when with_path; a model file names it in outputs.checkpoint),
// --checkpoint-every s and --resume FILE (docs/reliability.md, section 4.4).
struct CheckpointOptions {
  std::string path;     // written every `every` seconds and when the run stops before its end
  double every = 60.0;  // [s] of wall time, > 0
  std::string resume;   // the checkpoint to continue from
};
void AddCheckpointOptions(CLI::App& app, CheckpointOptions& options, bool with_path);

// The checkpoints of one dynamic run of `file`: reads the checkpoint to resume from (bad input
// when it is not one of this model and analysis), gives the run the state to continue from and
// the periodic writer (with extra() from the executable), and after the run writes where it
// ended when it stopped before its end and can continue (interrupted, a wall-time or step
// limit). path: the checkpoint file ("" none), option: its name in messages.
class Checkpointing {
 public:
  Checkpointing(const CheckpointOptions& options, std::string path, std::string option, const ModelFile& file);
  // The checkpoint resumed from, nullptr when the run starts at t0.
  const Checkpoint* resumed() const { return resumed_ ? &*resumed_ : nullptr; }
  // The lines of a CSV with a header to keep when resuming (the header and the samples up to
  // the checkpoint), -1 when not resuming.
  long kept_lines() const { return resumed_ ? 1 + resumed_->state.sample_count : -1; }
  void Attach(DynamicSettings& dyn, std::function<nlohmann::json()> extra);
  void Finish(const Trajectory& traj) const;

 private:
  std::string path_, option_, hash_;
  double every_;
  std::optional<Checkpoint> resumed_;
  std::function<nlohmann::json()> extra_;
};

// Write json to path ("-" = stdout) as one whole file (WriteOutput: a regular file via a
// temporary renamed into place, a device written through); a failure is an OutputError naming
// option, the path and the system's reason.
void WriteJson(const nlohmann::json& json, const std::string& path, const std::string& option = "--json");

}  // namespace ancf::cli
