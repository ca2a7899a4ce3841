// Shared command-line handling (see cli.hpp).
#include "scenarios/common/cli.hpp"

#include <unistd.h>

#include <csignal>
#include <new>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "engine/assembly/threads.hpp"
#include "engine/base/version.hpp"
#include "engine/element/kernel.hpp"
#include "engine/io/output_file.hpp"

namespace ancf::cli {
namespace {

// Rejects NaN and infinities, whatever the option.
const CLI::Validator kFinite(
    [](std::string& text) {
      double value = 0.0;
      if (CLI::detail::lexical_cast(text, value) && !std::isfinite(value)) {
        return text + " is not a finite number";
      }
      return std::string();
    },
    "");

// --threads of the running executable (one per process, like OMP_NUM_THREADS).
int requested_threads = 0;

Clock::time_point started = Clock::now();

// The failure summary (SetFailureSummary).
struct FailureSummary {
  std::string path, option;
  nlohmann::json base;
} failure_summary;

}  // namespace

void WriteFailureSummary(const std::string& app, const std::string& reason, const std::string& flag) {
  if (failure_summary.path.empty()) return;
  const FailureSummary summary = std::exchange(failure_summary, {});
  nlohmann::json j = summary.base;
  j["status"] = "failed";
  j["reason"] = reason;
  j["flag"] = flag;
  try {
    WriteJson(j, summary.path, summary.option);
  } catch (const std::exception& e) {
    std::cerr << app << ": output failure: " << e.what() << "\n";
  }
}

Failure FailureOf(const std::exception& e) {
  if (dynamic_cast<const OutputError*>(&e)) return {std::string("output failure: ") + e.what(), "OUTPUT_FAILED"};
  if (dynamic_cast<const std::bad_alloc*>(&e))
    return {std::string("out of memory (") + e.what() + ")", "OUT_OF_MEMORY"};
  // Anything else is a failure of the solver machinery (SUNDIALS setup, KLU).
  return {std::string("solver failure: ") + e.what(), "SOLVER_ERROR"};
}

namespace {

// SIGINT, SIGTERM: the first requests a stop, the second ends the process at once (by the
// signal's default action, after removing a temporary being written).
extern "C" void OnStopSignal(int signal) {
  if (StopRequested() == 0) {
    RequestStop(signal);
    return;
  }
  RemovePendingTemporary();
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

void InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // the solvers poll the request; a blocking write just goes on
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// A comma-separated list option (--elements 1,,2, --quadrature 4,2,2,) with an empty item is
// bad input: CLI11 would drop the item silently.
void RejectEmptyListItems(const CLI::App& app, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) continue;
    const std::size_t equals = arg.find('=');
    const std::string name = arg.substr(0, equals);
    const CLI::Option* option = app.get_option_no_throw(name);
    if (option == nullptr || option->get_delimiter() != ',') continue;
    const bool inline_value = equals != std::string::npos;
    if (!inline_value && i + 1 >= argc) continue;
    const std::string value = inline_value ? arg.substr(equals + 1) : argv[i + 1];
    if (value.empty() || value.front() == ',' || value.back() == ',' || value.find(",,") != std::string::npos) {
      throw std::invalid_argument(name + " " + value + ": an empty item in the comma-separated list");
    }
  }
}

}  // namespace

Clock::time_point Started() { return started; }

void WarnIgnored(const CLI::App& app, const std::vector<std::string>& options, const std::string& why) {
  std::string given;
  int count = 0;
  for (const std::string& name : options) {
    const CLI::Option* option = app.get_option_no_throw(name);
    if (option == nullptr || option->count() == 0) continue;
    given += (count++ > 0 ? ", " : "") + name;
  }
  if (count == 0) return;
  std::cerr << app.get_name() << ": warning: " << given << (count > 1 ? " do" : " does") << " not apply " << why
            << (count > 1 ? " and are" : " and is") << " ignored\n";
}

void WarnIgnoredIntegratorOptions(const CLI::App& app, const Analysis& a) {
  const std::string integrator(ToString(a.integrator));
  if (a.integrator == Integrator::kIda) {
    WarnIgnored(app, {"--dt", "--newton-tol", "--newton", "--rho-inf", "--alpha"}, "to --integrator ida");
    return;
  }
  std::vector<std::string> ignored{"--rtol", "--atol", "--min-step", "--max-order", "--linear-solver"};
  if (a.integrator != Integrator::kGeneralizedAlpha) ignored.push_back("--rho-inf");
  if (a.integrator != Integrator::kHht) ignored.push_back("--alpha");
  WarnIgnored(app, ignored, "to --integrator " + integrator);
}

void SetFailureSummary(const std::string& path, const std::string& option, const nlohmann::json& base) {
  failure_summary = {path, option, base};
}

void Configure(CLI::App& app) {
  // The version and the element kernel's instruction set (ANCFDAE_ISA).
  app.set_version_flag("--version",
                       [] { return std::string(kVersion) + ", element kernel " + kernel::KernelDescription(); });
  app.get_formatter()->column_width(34);
  requested_threads = 0;
  app.add_option("--threads", requested_threads,
                 "[-] threads of the element loops, 0 = automatic (OMP_NUM_THREADS or all hardware threads); "
                 "results are bitwise identical for every count (default 0)")
      ->type_name("N");
}

int Run(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  started = Clock::now();
  ClearStopRequest();
  InstallStopHandlers();
  const std::string name = app.get_name();
  try {
    RejectEmptyListItems(app, argc, argv);
    app.parse(argc, argv);
    // The element kernel is chosen once, here: a bad ANCFDAE_ISA is bad input.
    const std::string element_kernel = kernel::KernelDescription();
    const CLI::Option* verbose = app.get_option_no_throw("--verbose");
    if (verbose && verbose->count() > 0) std::cerr << name << ": element kernel " << element_kernel << "\n";
    SetElementThreads(requested_threads);
    const int code = body();
    const int signal = StopRequested();
    return signal != 0 ? 128 + signal : code;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    // A write that failed during the run (what was written before it stays), memory, or the
    // solver machinery.
    const Failure failure = FailureOf(e);
    const bool memory = failure.flag == "OUT_OF_MEMORY";
    std::cerr << name << (memory ? ": solver failure: " : ": ") << failure.reason << "\n";
    WriteFailureSummary(name, failure.reason, failure.flag);
    return kExitSolverFailure;
  }
}

CLI::Option* AddNumber(CLI::App& app, const std::string& name, double& value, const std::string& unit,
                       const std::string& text) {
  const std::string unit_text = unit.empty() ? "[-] " : "[" + unit + "] ";
  // One default per line: a text that states its own (a derived one, in words) keeps it.
  const bool own_default = text.find("(default ") != std::string::npos;
  return app.add_option(name, value, unit_text + text + (own_default ? "" : " (default " + FormatNumber(value) + ")"))
      ->check(kFinite)
      ->type_name("FLOAT");
}

CLI::Option* AddVector3(CLI::App& app, const std::string& name, Vec3& value, const std::string& unit,
                        const std::string& text) {
  const std::string shown = FormatNumber(value.x()) + "," + FormatNumber(value.y()) + "," + FormatNumber(value.z());
  CLI::Option* option = app.add_option_function<std::vector<double>>(
      name,
      [&value, name](const std::vector<double>& v) {
        if (v.size() != 3) {
          throw CLI::ValidationError(name, "expected 3 comma-separated numbers x,y,z, got " + std::to_string(v.size()));
        }
        value = Vec3(v[0], v[1], v[2]);
      },
      "[" + unit + "] " + text + " as x,y,z (default " + shown + ")");
  option->delimiter(',')->expected(1, 3)->check(kFinite)->type_name("X,Y,Z");
  return option;
}

CLI::Option* AddTaper(CLI::App& app, Taper& taper) {
  return app.add_option_function<std::string>(
      "--taper", [&taper](const std::string& name) { taper = ParseTaper(name); },
      "taper model: I, II (as published) or II-consistent (default " + std::string(ToString(taper)) + ")");
}

CLI::Option* AddFormulation(CLI::App& app, Formulation& formulation) {
  return app
      .add_option_function<std::string>(
          "--formulation", [&formulation](const std::string& name) { formulation = ParseFormulation(name); },
          "material integration: continuum (the paper's) or enhanced (locking remedy) (default " +
              std::string(ToString(formulation)) + ")")
      ->type_name("continuum|enhanced");
}

void AddSection(CLI::App& app, Section& section) {
  AddNumber(app, "--a0", section.a0, "m", "section side along y at x = 0");
  AddNumber(app, "--a1", section.a1, "m", "section side along y at x = L");
  AddNumber(app, "--b0", section.b0, "m", "section side along z at x = 0");
  AddNumber(app, "--b1", section.b1, "m", "section side along z at x = L");
}

void AddMaterial(CLI::App& app, Material& material, bool with_damping) {
  AddNumber(app, "--E", material.E, "Pa", "Young's modulus");
  AddNumber(app, "--nu", material.nu, "", "Poisson's ratio");
  AddNumber(app, "--rho", material.rho, "kg/m3", "density");
  if (with_damping) AddNumber(app, "--damping", material.damping, "s", "Kelvin-Voigt damping coefficient");
}

CLI::Option* AddQuadrature(CLI::App& app, Quadrature& quadrature) {
  const std::string shown =
      std::to_string(quadrature.nx) + "," + std::to_string(quadrature.ny) + "," + std::to_string(quadrature.nz);
  CLI::Option* option = app.add_option_function<std::vector<int>>(
      "--quadrature",
      [&quadrature](const std::vector<int>& n) {
        if (n.size() != 3) {
          throw CLI::ValidationError("--quadrature",
                                     "expected 3 comma-separated counts nx,ny,nz, got " + std::to_string(n.size()));
        }
        quadrature = Quadrature{n[0], n[1], n[2]};
        Validate(quadrature);
      },
      "Gauss points along x,y,z (default " + shown + ")");
  option->delimiter(',')->expected(1, 3)->type_name("NX,NY,NZ");
  return option;
}

CLI::Option* AddMaxSteps(CLI::App& app, long& value, const std::string& text) {
  return app
      .add_option_function<long>(
          "--max-steps",
          [&value](long n) {
            if (n < 1) throw std::invalid_argument("--max-steps = " + std::to_string(n) + ": must be >= 1");
            value = n;
          },
          "[-] at most this many " + text + " (default " + std::to_string(value) + ")")
      ->type_name("N");
}

CLI::Option* AddMaxSeconds(CLI::App& app, double& value) {
  const std::string shown = std::isfinite(value) ? FormatNumber(value) : std::string("none");
  return app
      .add_option_function<double>(
          "--max-seconds",
          [&value](double s) {
            if (!(s > 0.0)) throw std::invalid_argument("--max-seconds = " + FormatNumber(s) + " s: must be > 0");
            value = s;
          },
          "[s] wall-time limit of the run (default " + shown + ")")
      ->check(kFinite)
      ->type_name("FLOAT");
}

CLI::Option* AddMaxIterations(CLI::App& app, int& value, const std::string& text) {
  return app
      .add_option_function<int>(
          "--max-iterations",
          [&value](int n) {
            if (n < 1) throw std::invalid_argument("--max-iterations = " + std::to_string(n) + ": must be >= 1");
            value = n;
          },
          "[-] Newton iterations " + text + " (default " + std::to_string(value) + ")")
      ->type_name("N");
}

void CheckOutputs(const std::vector<std::pair<std::string, std::string>>& files, const std::string& vtk_dir,
                  const std::string& vtk_option) {
  for (const auto& [option, path] : files) {
    if (!path.empty()) CheckOutput(path, option);
  }
  CheckDistinctOutputs(files);
  if (!vtk_dir.empty()) CheckOutputFolder(vtk_dir, vtk_option);
}

bool Verbosity::progress() const { return !quiet && !log_progress && isatty(STDERR_FILENO) != 0; }

void AddVerbosity(CLI::App& app, Verbosity& verbosity) {
  CLI::Option* quiet = app.add_flag("--quiet", verbosity.quiet, "no progress on stderr");
  app.add_flag("--progress", verbosity.log_progress,
               "progress on stderr as log lines, one per percent with the ETA, also when it is not a terminal")
      ->excludes(quiet);
  app.add_flag("--verbose", verbosity.verbose, "solver history (per step) and statistics on stderr");
}

Progress::Progress(std::string app, const Verbosity& verbosity)
    : app_(std::move(app)), terminal_(verbosity.progress()), log_(verbosity.log_progress), start_(Clock::now()) {}

void Progress::Update(double fraction, const std::string& where) {
  if (!terminal_ && !log_) return;
  const Clock::time_point now = Clock::now();
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int percent = static_cast<int>(std::floor(100.0 * fraction));
  if (log_ ? percent <= last_percent_ : shown_ && now - last_shown_ < std::chrono::milliseconds(100)) return;
  last_percent_ = percent;
  last_shown_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  char line[256];
  std::snprintf(line, sizeof line, "%s: %3d %%  %s  elapsed %.1f s", app_.c_str(), percent, where.c_str(), elapsed);
  std::string text = line;
  if (fraction > start_fraction_) {
    std::snprintf(line, sizeof line, "  ETA %.1f s", elapsed * (1.0 - fraction) / (fraction - start_fraction_));
    text += line;
  }
  std::cerr << (log_ ? text + "\n" : "\r" + text + "   ") << std::flush;
  shown_ = true;
}

void Progress::Finish() {
  if (terminal_ && shown_) std::cerr << "\r" << std::string(80, ' ') << "\r" << std::flush;
  shown_ = false;
}

void AddCheckpointOptions(CLI::App& app, CheckpointOptions& options, bool with_path) {
  if (with_path) {
    app.add_option("--checkpoint", options.path,
                   "checkpoint file: the full state, written atomically every --checkpoint-every s and when the run "
                   "stops before its end (a signal, a limit)")
        ->type_name("FILE");
  }
  AddNumber(app, "--checkpoint-every", options.every, "s", "wall time between checkpoints")->check(CLI::PositiveNumber);
  app.add_option("--resume", options.resume,
                 "continue the run of this checkpoint (same model and options), appending to its CSV")
      ->type_name("FILE");
}

Checkpointing::Checkpointing(const CheckpointOptions& options, std::string path, std::string option,
                             const ModelFile& file)
    : path_(std::move(path)), option_(std::move(option)), hash_(ModelHash(file)), every_(options.every) {
  if (!options.resume.empty()) resumed_ = ReadCheckpoint(options.resume, "--resume", hash_);
}

void Checkpointing::Attach(DynamicSettings& dyn, std::function<nlohmann::json()> extra) {
  extra_ = std::move(extra);
  if (resumed_) dyn.resume = &resumed_->state;
  if (path_.empty()) return;
  dyn.checkpoint_every = every_;
  dyn.on_checkpoint = [this](const RunState& state) { WriteCheckpoint(path_, option_, {state, extra_()}, hash_); };
}

void Checkpointing::Finish(const Trajectory& traj) const {
  using Status = SolveReport::Status;
  const Status s = traj.report.status;
  if (path_.empty() || !(s == Status::kInterrupted || s == Status::kTimeLimit || s == Status::kStepLimit)) return;
  WriteCheckpoint(path_, option_, {traj.end, extra_()}, hash_);
}

void WriteJson(const nlohmann::json& json, const std::string& path, const std::string& option) {
  if (path == failure_summary.path) failure_summary = {};
  if (path == "-") std::cout << std::flush;  // keep the order with what went through std::cout
  // Invalid UTF-8 (a file name in a reason) is replaced, never an exception.
  WriteOutput(path, json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n", option);
}

nlohmann::json StatsJson(const IntegratorStats& stats, Integrator integrator) {
  nlohmann::json j = ancf::StatsJson(stats);
  if (integrator != Integrator::kIda) {
    j.erase("error_test_failures");
    j.erase("last_order");
  }
  return j;
}

std::string StatsLine(const std::string& app, Integrator integrator, const IntegratorStats& st) {
  std::ostringstream line;
  line << app << ": " << ToString(integrator) << ": " << st.steps << " steps, " << st.residual_evaluations
       << " residual evaluations, " << st.jacobian_evaluations << " Jacobian evaluations, " << st.newton_iterations
       << " Newton iterations, " << st.convergence_failures << " convergence failures";
  if (integrator == Integrator::kIda) line << ", " << st.error_test_failures << " error-test failures";
  line << ", last step " << FormatRounded(st.last_step) << " s";
  if (integrator == Integrator::kIda) line << ", last order " << st.last_order;
  return line.str();
}

std::function<void(const std::string&)> StderrLog(const std::string& app) {
  return [app](const std::string& line) { std::cerr << app << ": " << line << "\n"; };
}

nlohmann::json ModeJson(const Mode& m) {
  return {{"index", m.index},
          {"kind", std::string(ToString(m.kind))},
          {"frequency_hz", m.frequency_hz},
          {"omega_rad_s", m.omega_rad_s},
          {"growth_rate", m.growth_rate},
          {"energy_split",
           {{"axial", m.energy_split.axial},
            {"bending_y", m.energy_split.bending_y},
            {"bending_z", m.energy_split.bending_z},
            {"torsion", m.energy_split.torsion}}}};
}

bool StdoutTaken(std::initializer_list<std::string_view> paths) {
  return std::any_of(paths.begin(), paths.end(), [](std::string_view p) { return p == "-"; });
}

void WarnUnstable(const std::string& executable, const std::vector<Mode>& modes) {
  std::string rates;
  int count = 0;
  for (const Mode& m : modes) {
    if (m.kind != ModeKind::kUnstable) continue;
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.4g", m.growth_rate);
    rates += (count++ > 0 ? ", " : "") + std::string(rate);
  }
  if (count == 0) return;
  std::cerr << executable << ": warning: " << count << " unstable mode" << (count > 1 ? "s" : "")
            << " (omega^2 < 0, growth rates " << rates
            << " 1/s): the configuration is past a stability limit (a buckling load?)\n";
}

void ValidateMeshes(const TaperedBeamSpec& beam, const std::vector<int>& elements) {
  if (elements.empty()) throw std::invalid_argument("--elements: give at least one number of elements");
  for (int n : elements) {
    TaperedBeamSpec spec = beam;
    spec.elements = n;
    Validate(spec);
  }
}

void WarnStepGrid(const std::string& app, const Analysis& a, const std::string& dt, const std::string& output_dt) {
  if (a.type != AnalysisType::kDynamic || a.integrator == Integrator::kIda) return;
  const double ratio = a.dynamic.output_dt / a.alpha.dt;
  // Within the stepper's landing tolerance (a relative 1e-6 of the step) the step divides.
  if (std::abs(ratio - std::round(ratio)) <= 1e-6 * std::max(1.0, ratio)) return;
  if (ratio < 1.0) {
    std::cerr << app << ": warning: " << dt << " = " << FormatNumber(a.alpha.dt) << " s exceeds " << output_dt << " = "
              << FormatNumber(a.dynamic.output_dt) << " s: every step is shortened to the output interval\n";
    return;
  }
  std::cerr << app << ": warning: " << dt << " = " << FormatNumber(a.alpha.dt) << " s does not divide " << output_dt
            << " = " << FormatNumber(a.dynamic.output_dt) << " s: each output interval takes "
            << static_cast<long>(std::ceil(ratio)) << " steps, the last one shorter\n";
}

void AddTimeOptions(CLI::App& app, Analysis& a) {
  AddNumber(app, "--t-end", a.dynamic.t_end, "s", "end time");
  AddNumber(app, "--dt", a.alpha.dt, "s", "step of the built-in stepper");
  AddNumber(app, "--output-dt", a.dynamic.output_dt, "s", "output interval");
  AddNumber(app, "--rtol", a.ida.rtol, "", "IDA relative tolerance");
  AddNumber(app, "--newton-tol", a.alpha.rtol, "",
            "the built-in stepper's Newton tolerance (relative, on the weighted increment)");
}

void AddRunsOptions(CLI::App& app, StaticSettings& statics) {
  app.add_option("--load-steps", statics.load_steps, "[-] load increments (default 10)");
  AddMaxIterations(app, statics.max_iterations, "per load step");
  AddMaxSteps(app, statics.max_steps, "load-step attempts per run, bisections included");
  AddMaxSeconds(app, statics.max_seconds)->description("[s] wall-time limit of all runs together (default none)");
}

void AddDynamicRunJson(nlohmann::json& j, const Analysis& a, const Trajectory& traj, double wall) {
  if (a.integrator == Integrator::kIda) {
    j["input"]["rtol"] = a.ida.rtol;
  } else {
    j["input"]["dt"] = a.alpha.dt;
  }
  j["stats"] = StatsJson(traj.stats, a.integrator);
  j["stats"]["wall_seconds"] = wall;
  SetOutcome(j, traj.report);
}

void PrintDynamicRun(std::ostream& out, const Trajectory& traj, double wall) {
  out << "  status: " << StatusWord(traj.report) << (traj.report.ok() ? "" : " (" + traj.report.message + ")") << "\n"
      << "  steps " << traj.stats.steps << ", Newton iterations " << traj.stats.newton_iterations << ", wall time "
      << std::setprecision(3) << wall << " s\n";
}

void CheckStepFitsRun(const Analysis& a) {
  if (a.integrator != Integrator::kIda && a.alpha.dt > a.dynamic.t_end) {
    throw std::invalid_argument("--dt = " + FormatNumber(a.alpha.dt) +
                                " s: must not exceed --t-end = " + FormatNumber(a.dynamic.t_end) + " s");
  }
}

std::optional<SolveReport> RunSequence(
    std::size_t total, const StaticSettings& statics,
    const std::function<SolveReport(std::size_t, const StaticSettings&)>& run,
    const std::function<std::string(std::size_t)>& label,
    const std::function<void(std::size_t, const std::optional<SolveReport>&)>& after) {
  StaticSettings settings = statics;
  if (settings.started == Clock::time_point{}) settings.started = Started();
  const Deadline deadline(settings.max_seconds, settings.started);
  std::optional<SolveReport> failure;
  for (std::size_t k = 0; k < total; ++k) {
    if (auto stop = RunsStopped(deadline, k, total)) return failure ? failure : stop;
    const SolveReport report = run(k, settings);
    if (!report.ok() && !failure) {
      failure = report;
      failure->message = label(k) + ": " + failure->message;
    }
    after(k, failure);
    if (report.status == SolveReport::Status::kInterrupted) break;
  }
  return failure;
}

std::string StatusWord(const SolveReport& report) {
  if (report.ok()) return "success";
  return report.status == SolveReport::Status::kInterrupted ? "interrupted" : "failed";
}

void SetOutcome(nlohmann::json& j, const SolveReport& report) {
  j["status"] = StatusWord(report);
  j["reason"] = report.ok() ? nlohmann::json() : nlohmann::json(report.message);
  j["flag"] = report.flag;
}

void SetOutcome(nlohmann::json& j, const std::string& status, const std::optional<SolveReport>& failure) {
  const bool failed = status == "failed" && failure;
  j["status"] = failed && failure->status == SolveReport::Status::kInterrupted ? "interrupted" : status;
  j["reason"] = failed ? nlohmann::json(failure->message) : nlohmann::json();
  j["flag"] = failed ? nlohmann::json(failure->flag) : nlohmann::json();
}

std::optional<SolveReport> RunsStopped(const Deadline& deadline, std::size_t done, std::size_t total) {
  const StopCause cause = deadline.Check();
  if (cause == StopCause::kNone) return std::nullopt;
  return StoppedReport(deadline, cause, "",
                       " after " + std::to_string(done) + " of " + std::to_string(total) + " runs");
}

nlohmann::json BeamInputJson(Taper taper, Formulation formulation, double length, const Section& section,
                             const Material& material, bool with_damping) {
  nlohmann::json j = {{"taper", std::string(ToString(taper))},
                      {"formulation", std::string(ToString(formulation))},
                      {"length", length},
                      {"a0", section.a0},
                      {"a1", section.a1},
                      {"b0", section.b0},
                      {"b1", section.b1},
                      {"E", material.E},
                      {"nu", material.nu},
                      {"rho", material.rho}};
  if (with_damping) j["damping"] = material.damping;
  return j;
}

}  // namespace ancf::cli
