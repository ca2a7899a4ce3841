// ancfdae: the general runner of model files (docs/model-format.md). `ancfdae run MODEL.json`
// builds the model, runs its analysis (statics by KINSOL, dynamics by IDA or the generalized-alpha
// family, modes about the reference or a static equilibrium) and writes the JSON summary and the
// CSV probes; `ancfdae validate MODEL.json` only reads, checks and builds the model.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/analysis/analysis.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/assembly/constraint_rank.hpp"
#include "engine/io/model_file.hpp"
#include "engine/io/model_kinds.hpp"
#include "engine/io/vtk_writer.hpp"
#include "scenarios/common/cli.hpp"

namespace {

using nlohmann::json;

// The model file at path, with every reading error prefixed by the path.
ancf::ModelFile Load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return ancf::ReadModelFileText(text.str());
  } catch (const std::invalid_argument& e) {
    std::string message = path;
    message += ": ";
    message += e.what();
    throw std::invalid_argument(message);
  }
}

ancf::BuiltModel Build(const ancf::ModelFile& file, const std::string& path) {
  try {
    return ancf::BuildModel(file);
  } catch (const std::invalid_argument& e) {
    std::string message = path;
    message += ": ";
    message += e.what();
    throw std::invalid_argument(message);
  }
}

// The redundant equations removed, one line on stderr (unless --quiet).
void ReportRedundant(const ancf::BuiltModel& built, const ancf::cli::Verbosity& verbosity) {
  if (built.redundant.empty() || verbosity.quiet) return;
  std::cerr << "ancfdae: removed " << built.redundant.size() << " redundant constraint equations:";
  for (const ancf::RedundantEquation& r : built.redundant) {
    std::cerr << " " << r.description << " equation " << r.row << ";";
  }
  std::cerr << " the reactions of each redundant set are then one valid distribution among many\n";
}

// Bounds given on the command line, overriding the model file's (unset: keep the file's).
struct Bounds {
  long max_steps = 0;
  double max_seconds = std::numeric_limits<double>::quiet_NaN();
  int max_iterations = 0;

  // Into the analysis: statics (static, and the prestress of modal) or the integrator; the
  // wall-time limit counts from the executable's start.
  void Apply(ancf::Analysis& a) const {
    a.statics.started = ancf::cli::Started();
    a.dynamic.started = ancf::cli::Started();
    if (max_steps > 0) {
      a.statics.max_steps = max_steps;
      a.dynamic.max_steps = max_steps;
    }
    if (!std::isnan(max_seconds)) {
      a.statics.max_seconds = max_seconds;
      a.dynamic.max_seconds = max_seconds;
    }
    if (max_iterations > 0) {
      a.statics.max_iterations = max_iterations;
      a.ida.max_iterations = max_iterations;
      a.alpha.max_iterations = max_iterations;
    }
  }
};

// CSV of the probes (one row per snapshot, flushed) and their last values for the summary;
// columns and values come from the probe kinds (engine/io/model_kinds.hpp).
class ProbeOutput {
 public:
  // keep_lines >= 0: continue a resumed run's CSV after its first keep_lines lines.
  ProbeOutput(const ancf::ModelFile& file, const ancf::BuiltModel& built, const ancf::Assembly& assembly,
              const std::filesystem::path& path, const std::string& first_column, long keep_lines)
      : file_(file), built_(built), assembly_(assembly) {
    if (size() == 0) return;
    if (keep_lines >= 0) {
      csv_ = ancf::OutputStream::Continue(path.string(), "outputs.csv", keep_lines);
      return;
    }
    csv_ = ancf::OutputStream(path.string(), "outputs.csv");
    ancf::CsvRow header;
    header << first_column;
    for (int p = 0; p < size(); ++p) {
      for (const std::string& c : ancf::ProbeColumns(file_, Context(p))) header << c;
    }
    csv_.Write(header.str());
  }

  // One row, written whole; a non-finite value or a failed write is an OutputError.
  void Write(const ancf::ProbeSnapshot& s) {
    if (size() == 0) return;
    ancf::CsvRow row;
    row << s.t;
    last_.clear();
    for (int p = 0; p < size(); ++p) {
      last_.push_back(ancf::ProbeValues(file_, Context(p), s));
      for (double value : last_.back()) row << value;
    }
    csv_.Write(row.str());
  }

  // Closes the CSV, checking the close.
  void Close() { csv_.Close(); }

  // {name: [values]} of the last snapshot written.
  json Last() const {
    json j = json::object();
    for (std::size_t p = 0; p < last_.size(); ++p) {
      j[ancf::ProbeName(file_.outputs.probes[p], static_cast<int>(p))] = last_[p];
    }
    return j;
  }

 private:
  int size() const { return static_cast<int>(file_.outputs.probes.size()); }
  ancf::ProbeContext Context(int p) const { return {built_, assembly_, p}; }

  const ancf::ModelFile& file_;
  const ancf::BuiltModel& built_;
  const ancf::Assembly& assembly_;
  ancf::OutputStream csv_;
  std::vector<std::vector<double>> last_;
};

// A solver's report: status success/failed, the outcome in the engine's terms (success,
// no-convergence, evaluation-failed, singular, step-limit, time-limit, interrupted), the reason,
// the solver's flag and its Newton iterations.
json ReportJson(const ancf::SolveReport& r) {
  return {{"status", ancf::cli::StatusWord(r)},
          {"outcome", std::string(ancf::ToString(r.status))},
          {"message", r.message},
          {"flag", r.flag},
          {"iterations", r.iterations}};
}

// "  reason: ...\n" for a failed report, nothing for a successful one.
std::string Reason(const ancf::SolveReport& r) { return r.ok() ? "" : "  reason: " + r.message + "\n"; }

void PrintProbes(const json& probes) {
  for (auto it = probes.begin(); it != probes.end(); ++it) {
    std::cout << "  " << it.key() << ":";
    for (const json& v : it.value()) std::cout << " " << std::setprecision(6) << v.get<double>();
    std::cout << "\n";
  }
}

int RunModel(const std::string& path, const std::string& out_dir, const Bounds& bounds,
             const ancf::cli::CheckpointOptions& checkpoint, const ancf::cli::Verbosity& verbosity) {
  ancf::ModelFile file = Load(path);
  bounds.Apply(file.analysis);
  file.analysis.dynamic.keep_samples = false;  // streamed to the CSV and VTK writers as they come
  if (verbosity.verbose) file.analysis.dynamic.log = ancf::cli::StderrLog("ancfdae");
  const ancf::BuiltModel built = Build(file, path);
  const ancf::Model& model = built.model;
  const ancf::Assembly assembly(model);
  if (built.moving) file.analysis.dynamic.v0 = built.v0;
  ReportRedundant(built, verbosity);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::invalid_argument("--out " + out_dir + ": cannot create the folder: " + ec.message());
  const std::filesystem::path dir(out_dir);
  // Every output before any work: a bad one is bad input, not a lost run.
  const std::string summary_path = (dir / file.outputs.summary).string();
  const std::string csv_path = file.outputs.probes.empty() ? "" : (dir / file.outputs.csv).string();
  const std::string checkpoint_path = file.outputs.checkpoint.empty() ? "" : (dir / file.outputs.checkpoint).string();
  const bool dynamic = file.analysis.type == ancf::AnalysisType::kDynamic;
  if (!dynamic && (!checkpoint.resume.empty() || !checkpoint_path.empty())) {
    throw std::invalid_argument(std::string(checkpoint.resume.empty() ? "outputs.checkpoint" : "--resume") +
                                ": only a dynamic analysis has checkpoints");
  }
  ancf::cli::CheckOutputs(
      {{"outputs.summary", summary_path}, {"outputs.csv", csv_path}, {"outputs.checkpoint", checkpoint_path}},
      file.outputs.vtk.empty() ? "" : (dir / file.outputs.vtk).string(), "outputs.vtk");
  // A run to continue: its checkpoint must be of this model and analysis.
  ancf::cli::Checkpointing checkpoints(checkpoint, checkpoint_path, "outputs.checkpoint", file);
  const ancf::Checkpoint* resumed = checkpoints.resumed();
  checkpoints.Attach(file.analysis.dynamic, [] { return nlohmann::json::object(); });
  const ancf::Analysis& a = file.analysis;

  json j;
  j["model"] = path;
  j["title"] = file.title;
  j["bodies"] = model.bodies().size();
  j["nodes"] = model.num_nodes();
  j["dofs"] = model.num_dofs();
  j["constraints"] = model.constraints().size();
  j["redundant_removed"] = built.redundant.size();
  j["redundant"] = json::array();
  for (const ancf::RedundantEquation& r : built.redundant) {
    j["redundant"].push_back({{"constraint", r.constraint}, {"equation", r.row}, {"description", r.description}});
  }
  j["analysis"] = std::string(ancf::ToString(a.type));
  // From here on, a failure of the machinery (memory, a solver's set-up) still writes the summary.
  ancf::cli::SetFailureSummary(summary_path, "outputs.summary", j);
  ancf::cli::WarnStepGrid("ancfdae", file.analysis, "analysis.dt", "analysis.output_dt");
  // A failed write (CSV row, VTK frame) or a non-finite value stops the run: the summary then
  // says so, and the rows written before it stay.
  bool ok = false;
  try {
    // One probe row per dynamic sample, streamed; one at the end of statics and modal analyses.
    ProbeOutput out(file, built, assembly, dir / file.outputs.csv,
                    a.type == ancf::AnalysisType::kDynamic ? "t" : "load_factor", checkpoints.kept_lines());
    std::unique_ptr<ancf::VtkSeries> vtk;
    if (!file.outputs.vtk.empty() && a.type == ancf::AnalysisType::kDynamic) {
      vtk = std::make_unique<ancf::VtkSeries>(model, dir / file.outputs.vtk, "dynamic");
      if (resumed) vtk->Continue(resumed->state.sample_count);
    }
    const ancf::DynamicSettings& dyn = a.dynamic;
    ancf::cli::Progress progress("ancfdae", verbosity);
    if (resumed) progress.StartAt((resumed->state.t - dyn.t0) / (dyn.t_end - dyn.t0));
    auto on_sample = [&](const ancf::Sample& sample) {
      out.Write({sample.t, &sample.q, &sample.v, &sample.lambda, {sample.t, 1.0}, sample.kinetic});
      if (vtk) vtk->Write(sample.t, sample.q, sample.v);
      progress.Update((sample.t - dyn.t0) / (dyn.t_end - dyn.t0), "t = " + ancf::FormatRounded(sample.t, 4) + " s");
    };
    const ancf::AnalysisResult r = ancf::RunAnalysis(assembly, a, on_sample);
    if (dynamic) checkpoints.Finish(r.trajectory);
    ok = r.report().ok();
    if (a.type == ancf::AnalysisType::kStatic) {
      // Statics: the probes at the last converged load factor; ParaView: the reference (load
      // factor 0) and the solution.
      const ancf::StaticResult& s = r.statics;
      out.Write({s.load_factor, &s.q, nullptr, &s.lambda, {a.statics.time, s.load_factor}, 0.0});
      if (!file.outputs.vtk.empty()) {
        ancf::VtkSeries series(model, dir / file.outputs.vtk, "static");
        series.Write(0.0, model.reference(), Eigen::VectorXd());
        series.Write(s.load_factor, s.q, Eigen::VectorXd());
      }
      j["report"] = ReportJson(s.report);
      const ancf::Stability& st = r.stability;
      j["stability"] = {{"checked", st.checked},
                        {"stable", st.checked ? json(st.stable) : json()},
                        {"negative_eigenvalues", st.checked ? json(st.negative_eigenvalues) : json()},
                        {"lowest_omega2", st.checked ? json(st.lowest_omega2) : json()}};
      if (!st.message.empty()) j["stability"]["message"] = st.message;
      if (st.checked && !st.stable) {
        std::cerr << "ancfdae: warning: the equilibrium is unstable (" << st.negative_eigenvalues
                  << " negative eigenvalues of the constrained tangent among the lowest " << ancf::kStabilityModes
                  << "): a compressive load past buckling?\n";
      }
      j["load_factor"] = s.load_factor;
      j["load_steps"] = s.steps.size();
      j["newton_iterations"] = s.report.iterations;
      j["probes"] = out.Last();
      std::cout << "ancfdae: static, " << (ok ? "converged" : ancf::cli::StatusWord(s.report)) << ", load factor "
                << s.load_factor << ", " << s.report.iterations << " Newton iterations in " << s.steps.size()
                << " load steps" << (st.checked ? (st.stable ? ", stable" : ", unstable") : "") << "\n"
                << Reason(s.report);
    } else if (a.type == ancf::AnalysisType::kDynamic) {
      progress.Finish();
      const ancf::Trajectory& traj = r.trajectory;
      j["integrator"] = std::string(ancf::ToString(a.integrator));
      j["report"] = ReportJson(traj.report);
      j["t_reached"] = traj.t_reached;
      j["start"] = {{"position_move", traj.start.position_move}, {"velocity_change", traj.start.velocity_change}};
      j["samples"] = traj.sample_count;
      j["resumed_from"] = resumed ? nlohmann::json(resumed->state.t) : nlohmann::json();
      j["stats"] = ancf::cli::StatsJson(traj.stats, a.integrator);
      j["final_time"] = traj.samples.empty() ? traj.end.t : traj.samples.back().t;
      j["probes"] = out.Last();
      std::cout << "ancfdae: dynamic (" << ancf::ToString(a.integrator) << "), " << ancf::cli::StatusWord(traj.report)
                << ", t = " << j["final_time"].get<double>() << " s, " << traj.stats.steps << " steps, "
                << traj.stats.newton_iterations << " Newton iterations\n"
                << Reason(traj.report);
    } else {
      // Modes about the reference, or about the static equilibrium under the loads (prestress);
      // the probes at that configuration.
      const Eigen::VectorXd q = a.prestress ? r.statics.q : model.reference();
      const Eigen::VectorXd lambda = a.prestress ? r.statics.lambda : Eigen::VectorXd::Zero(assembly.num_lambda());
      const double load_factor = a.prestress ? r.statics.load_factor : 0.0;
      if (a.prestress) {
        j["prestress"] = ReportJson(r.statics.report);
        j["prestress"]["load_factor"] = r.statics.load_factor;
        std::cout << "ancfdae: prestress "
                  << (r.statics.report.ok() ? "converged" : ancf::cli::StatusWord(r.statics.report)) << ", "
                  << r.statics.report.iterations << " Newton iterations\n"
                  << Reason(r.statics.report);
      }
      out.Write({load_factor, &q, nullptr, &lambda, {a.statics.time, load_factor}, 0.0});
      j["probes"] = out.Last();
      if (!a.prestress || r.statics.report.ok()) {
        const ancf::ModalResult& m = r.modes;
        if (!file.outputs.vtk.empty()) ancf::WriteModeShapes(model, m, dir / file.outputs.vtk, "modal");
        j["report"] = ReportJson(m.report);
        ancf::cli::WarnUnstable("ancfdae", m.modes);
        j["modes"] = json::array();
        std::cout << "ancfdae: modal (" << m.report.message << ")\n  index  kind          f [Hz]\n";
        for (const ancf::Mode& mode : m.modes) {
          j["modes"].push_back(ancf::cli::ModeJson(mode));
          std::cout << std::setw(7) << mode.index << "  " << std::left << std::setw(10) << ancf::ToString(mode.kind)
                    << std::right << std::setw(12) << std::setprecision(6) << mode.frequency_hz << "\n";
        }
      } else {
        j["report"] = j["prestress"];
      }
    }
    j["status"] = ancf::cli::StatusWord(r.report());
    j["reason"] = ok ? json() : j["report"]["message"];
    j["flag"] = j["report"]["flag"];
    // --verbose: the integrator's statistics in words (the history went to stderr as it came).
    if (verbosity.verbose && a.type == ancf::AnalysisType::kDynamic) {
      std::cerr << ancf::cli::StatsLine("ancfdae", a.integrator, r.trajectory.stats) << "\n";
    }
    out.Close();
    PrintProbes(j["probes"]);
  } catch (const ancf::OutputError& e) {
    std::cerr << "ancfdae: output failure: " << e.what() << "\n";
    ok = false;
    j["status"] = "failed";
    j["reason"] = std::string("output failure: ") + e.what();
    j["flag"] = "OUTPUT_FAILED";
  }
  ancf::cli::WriteJson(j, summary_path, "outputs.summary");
  return ok ? ancf::cli::kExitSuccess : ancf::cli::kExitSolverFailure;
}

int ValidateModel(const std::string& path) {
  const ancf::ModelFile file = Load(path);
  const ancf::BuiltModel built = Build(file, path);
  ReportRedundant(built, {});
  std::cout << path << ": valid (" << built.model.bodies().size() + built.model.rigid_bodies().size() << " bodies, "
            << built.model.num_nodes() << " nodes, " << built.model.constraints().size() << " constraints, "
            << built.redundant.size() << " redundant equations removed)\n";
  return ancf::cli::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Run or check a model file (format: docs/model-format.md)", "ancfdae"};
  ancf::cli::Configure(app);
  app.require_subcommand(1);
  std::string run_path, validate_path, out_dir = ".";
  CLI::App* run =
      app.add_subcommand("run", "run the model's analysis; write its JSON summary and CSV probes into --out");
  run->add_option("MODEL", run_path, "model file")->required()->type_name("MODEL.json");
  run->add_option("--out", out_dir, "output folder, created when missing (default .)")->type_name("DIR");
  ancf::cli::Verbosity verbosity;
  ancf::cli::AddVerbosity(*run, verbosity);
  Bounds bounds;
  ancf::cli::CheckpointOptions checkpoint;
  ancf::cli::AddCheckpointOptions(*run, checkpoint, false);
  ancf::cli::AddMaxSteps(*run, bounds.max_steps,
                         "steps: time steps (dynamic) or load-step attempts (static, prestress)")
      ->description(
          "[-] at most this many time steps (dynamic) or load-step attempts (static, prestress); "
          "overrides the file's max_steps (default the file's)");
  ancf::cli::AddMaxSeconds(*run, bounds.max_seconds)
      ->description("[s] wall-time limit of the analysis; overrides the file's max_seconds (default the file's)");
  ancf::cli::AddMaxIterations(*run, bounds.max_iterations, "")
      ->description(
          "[-] Newton iterations per step or load step; overrides the file's max_iterations (default "
          "the file's)");
  CLI::App* validate = app.add_subcommand("validate", "read, check and build the model without running it");
  // The executable's own options (--threads) are taken after the subcommand too.
  run->fallthrough();
  validate->fallthrough();
  validate->add_option("MODEL", validate_path, "model file")->required()->type_name("MODEL.json");
  return ancf::cli::Run(app, argc, argv, [&]() {
    return validate->parsed() ? ValidateModel(validate_path)
                              : RunModel(run_path, out_dir, bounds, checkpoint, verbosity);
  });
}
