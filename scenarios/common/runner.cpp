// Runs of model files (see runner.hpp).
#include "scenarios/common/runner.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/analysis/analysis.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/io/json_reader.hpp"
#include "engine/io/model_kinds.hpp"
#include "engine/io/vtk_writer.hpp"

namespace ancf::cli {
namespace {

using nlohmann::json;

// A solver's report: status success/failed, the outcome in the engine's terms (success,
// no-convergence, evaluation-failed, singular, step-limit, time-limit, interrupted), the reason,
// the solver's flag and its Newton iterations.
json ReportJson(const SolveReport& r) {
  return {{"status", StatusWord(r)},
          {"outcome", std::string(ToString(r.status))},
          {"message", r.message},
          {"flag", r.flag},
          {"iterations", r.iterations}};
}

// "  reason: ...\n" for a failed report, nothing for a successful one.
std::string Reason(const SolveReport& r) { return r.ok() ? "" : "  reason: " + r.message + "\n"; }

void PrintProbes(const json& probes) {
  for (auto it = probes.begin(); it != probes.end(); ++it) {
    std::cout << "  " << it.key() << ":";
    for (const json& v : it.value()) std::cout << " " << std::setprecision(6) << v.get<double>();
    std::cout << "\n";
  }
}

// A failed write: the run stops, the summary says so (the first failure, when there are two).
void OutputFailed(const OutputError& e, const ModelRunOptions& options, json& j) {
  if (options.print) std::cerr << options.app << ": output failure: " << e.what() << "\n";
  if (j.value("flag", json()) == "OUTPUT_FAILED") return;
  j["status"] = "failed";
  j["reason"] = std::string("output failure: ") + e.what();
  j["flag"] = "OUTPUT_FAILED";
}

// Where the outputs go: each file under the folder, "" for none (no folder, or not asked for).
struct OutputPaths {
  std::filesystem::path dir;
  std::string In(const std::string& name) const { return dir.empty() || name.empty() ? "" : (dir / name).string(); }
};

}  // namespace

void ReportRedundant(const std::string& app, const BuiltModel& built) {
  if (built.redundant.empty()) return;
  std::cerr << app << ": removed " << built.redundant.size() << " redundant constraint equations:";
  for (const RedundantEquation& r : built.redundant) std::cerr << " " << r.description << " equation " << r.row << ";";
  std::cerr << " the reactions of each redundant set are then one valid distribution among many\n";
}

json ParseOverrides(const std::vector<std::string>& settings, const std::string& option) {
  json overrides = json::object();
  for (const std::string& s : settings) {
    const auto [key, value] = json_io::ParseOverride(s, option);
    overrides[key] = value;
  }
  return overrides;
}

ProbeOutput::ProbeOutput(const ModelFile& file, const BuiltModel& built, const Assembly& assembly,
                         const ProbeFiles& files, ModelRun* run, bool keep_rows, bool keep_state)
    : file_(file), built_(built), assembly_(assembly), run_(run), keep_rows_(keep_rows), keep_state_(keep_state) {
  std::vector<Hdf5Probe> columns;
  for (int p = 0; p < size(); ++p) {
    columns.push_back({ProbeName(file_.outputs.probes[p], p), ProbeColumns(file_, Context(p))});
    if (run_ && keep_rows_) run_->probes.push_back({columns.back().name, columns.back().columns, {}});
  }
  if (!files.hdf5.empty()) {
    hdf5_ = files.keep_lines >= 0
                ? Hdf5Trajectory::Continue(files.hdf5, files.hdf5_option, files.keep_lines - 1, columns)
                : Hdf5Trajectory(files.hdf5, files.hdf5_option, WriteModelFile(file).dump(), assembly.num_q(),
                                 assembly.num_lambda(), files.with_v, columns);
  }
  if (size() == 0 || files.csv.empty()) return;
  if (files.keep_lines >= 0) {
    csv_ = OutputStream::Continue(files.csv, files.csv_option, files.keep_lines);
    return;
  }
  csv_ = OutputStream(files.csv, files.csv_option);
  CsvRow header;
  header << files.first_column;
  for (const Hdf5Probe& p : columns) {
    for (const std::string& c : p.columns) header << c;
  }
  csv_.Write(header.str());
}

void ProbeOutput::Write(const ProbeSnapshot& s) {
  std::vector<std::vector<double>> values;
  for (int p = 0; p < size(); ++p) values.push_back(ProbeValues(file_, Context(p), s));
  // The row is formed with or without a CSV: a non-finite value is an output failure either way.
  if (size() > 0) {
    CsvRow row;
    row << s.t;
    for (const std::vector<double>& v : values) {
      for (double value : v) row << value;
    }
    if (csv_.is_open()) csv_.Write(row.str());
  }
  if (hdf5_.is_open()) hdf5_.Write(s.t, *s.q, s.v ? *s.v : Eigen::VectorXd(), *s.lambda, values);
  if (run_ && keep_rows_) {
    run_->t.push_back(s.t);
    for (int p = 0; p < size(); ++p) {
      run_->probes[p].values.insert(run_->probes[p].values.end(), values[p].begin(), values[p].end());
    }
  }
  if (run_ && keep_state_) {
    run_->q.push_back(*s.q);
    run_->v.push_back(s.v ? *s.v : Eigen::VectorXd());
    run_->lambda.push_back(*s.lambda);
  }
  last_ = std::move(values);
}

json ProbeOutput::Last() const {
  json j = json::object();
  for (std::size_t p = 0; p < last_.size(); ++p) {
    j[ProbeName(file_.outputs.probes[p], static_cast<int>(p))] = last_[p];
  }
  return j;
}

void ProbeOutput::Finish(const json& summary) {
  hdf5_.Close(summary.dump(-1, ' ', false, json::error_handler_t::replace));
}

void CheckHdf5Output(const std::string& path, const std::string& option, const ModelFile& file) {
  if (path.empty()) return;
  if (CheckOutput(path, option) != OutputKind::kRegular) {
    throw std::invalid_argument(option + " " + path +
                                ": an HDF5 file must be a regular file, not standard output or a device");
  }
  // Each probe is a dataset probes/NAME.
  for (std::size_t p = 0; p < file.outputs.probes.size(); ++p) {
    const std::string name = ProbeName(file.outputs.probes[p], static_cast<int>(p));
    if (name.find('/') != std::string::npos || name == "." || name == "..") {
      throw std::invalid_argument(json_io::Item("outputs.probes", p) + ".name: '" + name +
                                  "': not a name for an HDF5 dataset (no '/', not . or ..), needed by " + option);
    }
  }
}

CLI::Option* AddHdf5Option(CLI::App& app, std::string& path) {
  return app
      .add_option("--hdf5", path,
                  "HDF5 trajectory: t, q, v, lambda and the model's probes per output time, flushed at each "
                  "(docs/model-format.md)")
      ->type_name("FILE");
}

std::unique_ptr<ProbeOutput> ScenarioHdf5(const ModelFile& file, const BuiltModel& built, const Assembly& assembly,
                                          const std::string& path, long keep_lines) {
  if (path.empty()) return nullptr;
  ProbeFiles files;
  files.hdf5 = path;
  files.hdf5_option = "--hdf5";
  files.keep_lines = keep_lines;
  return std::make_unique<ProbeOutput>(file, built, assembly, files);
}

void RunBounds::Apply(Analysis& a, Clock::time_point started) const {
  a.statics.started = started;
  a.dynamic.started = started;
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

json LoadModelJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return Labelled(path, [&] { return json_io::ParseText(text.str()); });
}

BuiltModel BuildModelFile(const json& model, const ModelRunOptions& options, ModelFile& file) {
  return Labelled(options.label, [&] {
    json j = model;
    for (auto it = options.overrides.begin(); it != options.overrides.end(); ++it) {
      json_io::ApplyOverride(j, it.key(), it.value());
    }
    file = ReadModelFile(j);
    return BuildModel(file);
  });
}

void RunModelFile(const json& model, const ModelRunOptions& options, ModelRun& run) {
  ModelFile file;
  const BuiltModel built = BuildModelFile(model, options, file);
  options.bounds.Apply(file.analysis, options.started);
  file.analysis.dynamic.keep_samples = false;  // streamed to the writers as they come
  if (options.verbosity.verbose) file.analysis.dynamic.log = StderrLog(options.app);
  const Model& m = built.model;
  const Assembly assembly(m);
  if (built.moving) file.analysis.dynamic.v0 = built.v0;
  if (options.print && !options.verbosity.quiet) ReportRedundant(options.app, built);
  const OutputPaths paths{options.out_dir};
  if (!options.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(options.out_dir, ec);
    if (ec) throw std::invalid_argument("--out " + options.out_dir + ": cannot create the folder: " + ec.message());
  }
  // Every output before any work: a bad one is bad input, not a lost run.
  const std::string summary_path = paths.In(file.outputs.summary);
  const std::string csv_path = file.outputs.probes.empty() ? "" : paths.In(file.outputs.csv);
  const std::string checkpoint_path = paths.In(file.outputs.checkpoint);
  const std::string vtk_path = paths.In(file.outputs.vtk);
  const std::string hdf5_path = paths.In(file.outputs.hdf5);
  const bool dynamic = file.analysis.type == AnalysisType::kDynamic;
  if (!dynamic && (!options.checkpoint.resume.empty() || !checkpoint_path.empty())) {
    throw std::invalid_argument(std::string(options.checkpoint.resume.empty() ? "outputs.checkpoint" : "--resume") +
                                ": only a dynamic analysis has checkpoints");
  }
  CheckHdf5Output(hdf5_path, "outputs.hdf5", file);
  CheckOutputs({{"outputs.summary", summary_path},
                {"outputs.csv", csv_path},
                {"outputs.hdf5", hdf5_path},
                {"outputs.checkpoint", checkpoint_path}},
               vtk_path, "outputs.vtk");
  // A run to continue: its checkpoint must be of this model and analysis.
  Checkpointing checkpoints(options.checkpoint, checkpoint_path, "outputs.checkpoint", file);
  const Checkpoint* resumed = checkpoints.resumed();
  checkpoints.Attach(file.analysis.dynamic, [] { return json::object(); });
  const Analysis& a = file.analysis;

  json& j = run.summary;
  j = json::object();
  j["model"] = options.label;
  j["title"] = file.title;
  if (!options.overrides.empty()) j["overrides"] = options.overrides;
  j["bodies"] = m.bodies().size();
  j["nodes"] = m.num_nodes();
  j["dofs"] = m.num_dofs();
  j["constraints"] = m.constraints().size();
  j["redundant_removed"] = built.redundant.size();
  j["redundant"] = json::array();
  for (const RedundantEquation& r : built.redundant) {
    j["redundant"].push_back({{"constraint", r.constraint}, {"equation", r.row}, {"description", r.description}});
  }
  j["analysis"] = std::string(ToString(a.type));
  // From here on, a failure of the machinery (memory, a solver's set-up) still writes the summary.
  SetFailureSummary(summary_path, "outputs.summary", j);
  if (options.print) WarnStepGrid(options.app, file.analysis, "analysis.dt", "analysis.output_dt");
  // A failed write (CSV row, VTK frame) or a non-finite value stops the run: the summary then
  // says so, and the rows written before it stay.
  bool ok = false;
  std::ostringstream discarded;
  std::ostream& human = options.print ? static_cast<std::ostream&>(std::cout) : discarded;
  std::unique_ptr<ProbeOutput> output;
  try {
    // One probe row per dynamic sample, streamed; one at the end of statics and modal analyses.
    ProbeFiles files;
    files.csv = csv_path;
    files.hdf5 = hdf5_path;
    files.first_column = dynamic ? "t" : "load_factor";
    files.with_v = dynamic;
    files.keep_lines = checkpoints.kept_lines();
    output = std::make_unique<ProbeOutput>(file, built, assembly, files, &run, options.keep_rows, options.keep_state);
    ProbeOutput& probes = *output;
    std::unique_ptr<VtkSeries> vtk;
    if (!vtk_path.empty() && dynamic) {
      vtk = std::make_unique<VtkSeries>(m, vtk_path, "dynamic");
      if (resumed) vtk->Continue(resumed->state.sample_count);
    }
    const DynamicSettings& dyn = a.dynamic;
    Progress progress(options.app, options.verbosity);
    if (resumed) progress.StartAt((resumed->state.t - dyn.t0) / (dyn.t_end - dyn.t0));
    auto on_sample = [&](const Sample& sample) {
      probes.Write({sample.t, &sample.q, &sample.v, &sample.lambda, {sample.t, 1.0}, sample.kinetic});
      if (vtk) vtk->Write(sample.t, sample.q, sample.v);
      progress.Update((sample.t - dyn.t0) / (dyn.t_end - dyn.t0), "t = " + FormatRounded(sample.t, 4) + " s");
    };
    const AnalysisResult r = RunAnalysis(assembly, a, on_sample);
    if (dynamic) checkpoints.Finish(r.trajectory);
    ok = r.report().ok();
    if (a.type == AnalysisType::kStatic) {
      // Statics: the probes at the last converged load factor; ParaView: the reference (load
      // factor 0) and the solution.
      const StaticResult& s = r.statics;
      probes.Write({s.load_factor, &s.q, nullptr, &s.lambda, {a.statics.time, s.load_factor}, 0.0});
      if (!vtk_path.empty()) {
        VtkSeries series(m, vtk_path, "static");
        series.Write(0.0, m.reference(), Eigen::VectorXd());
        series.Write(s.load_factor, s.q, Eigen::VectorXd());
      }
      j["report"] = ReportJson(s.report);
      const Stability& st = r.stability;
      j["stability"] = {{"checked", st.checked},
                        {"stable", st.checked ? json(st.stable) : json()},
                        {"negative_eigenvalues", st.checked ? json(st.negative_eigenvalues) : json()},
                        {"lowest_omega2", st.checked ? json(st.lowest_omega2) : json()}};
      if (!st.message.empty()) j["stability"]["message"] = st.message;
      if (st.checked && !st.stable && options.print) {
        std::cerr << options.app << ": warning: the equilibrium is unstable (" << st.negative_eigenvalues
                  << " negative eigenvalues of the constrained tangent among the lowest " << kStabilityModes
                  << "): a compressive load past buckling?\n";
      }
      j["load_factor"] = s.load_factor;
      j["load_steps"] = s.steps.size();
      j["newton_iterations"] = s.report.iterations;
      j["probes"] = probes.Last();
      human << options.app << ": static, " << (ok ? "converged" : StatusWord(s.report)) << ", load factor "
            << s.load_factor << ", " << s.report.iterations << " Newton iterations in " << s.steps.size()
            << " load steps" << (st.checked ? (st.stable ? ", stable" : ", unstable") : "") << "\n"
            << Reason(s.report);
    } else if (dynamic) {
      progress.Finish();
      const Trajectory& traj = r.trajectory;
      j["integrator"] = std::string(ToString(a.integrator));
      j["report"] = ReportJson(traj.report);
      j["t_reached"] = traj.t_reached;
      j["start"] = {{"position_move", traj.start.position_move}, {"velocity_change", traj.start.velocity_change}};
      j["samples"] = traj.sample_count;
      j["resumed_from"] = resumed ? json(resumed->state.t) : json();
      j["stats"] = StatsJson(traj.stats, a.integrator);
      j["final_time"] = traj.samples.empty() ? traj.end.t : traj.samples.back().t;
      j["probes"] = probes.Last();
      human << options.app << ": dynamic (" << ToString(a.integrator) << "), " << StatusWord(traj.report)
            << ", t = " << j["final_time"].get<double>() << " s, " << traj.stats.steps << " steps, "
            << traj.stats.newton_iterations << " Newton iterations\n"
            << Reason(traj.report);
    } else {
      // Modes about the reference, or about the static equilibrium under the loads (prestress);
      // the probes at that configuration.
      const Eigen::VectorXd q = a.prestress ? r.statics.q : m.reference();
      const Eigen::VectorXd lambda = a.prestress ? r.statics.lambda : Eigen::VectorXd::Zero(assembly.num_lambda());
      const double load_factor = a.prestress ? r.statics.load_factor : 0.0;
      if (a.prestress) {
        j["prestress"] = ReportJson(r.statics.report);
        j["prestress"]["load_factor"] = r.statics.load_factor;
        human << options.app << ": prestress " << (r.statics.report.ok() ? "converged" : StatusWord(r.statics.report))
              << ", " << r.statics.report.iterations << " Newton iterations\n"
              << Reason(r.statics.report);
      }
      probes.Write({load_factor, &q, nullptr, &lambda, {a.statics.time, load_factor}, 0.0});
      j["probes"] = probes.Last();
      if (!a.prestress || r.statics.report.ok()) {
        const ModalResult& modal = r.modes;
        if (!vtk_path.empty()) WriteModeShapes(m, modal, vtk_path, "modal");
        j["report"] = ReportJson(modal.report);
        if (options.print) WarnUnstable(options.app, modal.modes);
        j["modes"] = json::array();
        human << options.app << ": modal (" << modal.report.message << ")\n  index  kind          f [Hz]\n";
        for (const Mode& mode : modal.modes) {
          j["modes"].push_back(ModeJson(mode));
          human << std::setw(7) << mode.index << "  " << std::left << std::setw(10) << ToString(mode.kind) << std::right
                << std::setw(12) << std::setprecision(6) << mode.frequency_hz << "\n";
        }
        run.modes = modal.modes;
      } else {
        j["report"] = j["prestress"];
      }
    }
    j["status"] = StatusWord(r.report());
    j["reason"] = ok ? json() : j["report"]["message"];
    j["flag"] = j["report"]["flag"];
    // --verbose: the integrator's statistics in words (the history went to stderr as it came).
    if (options.verbosity.verbose && dynamic)
      std::cerr << StatsLine(options.app, a.integrator, r.trajectory.stats) << "\n";
    probes.Close();
    if (options.print) PrintProbes(j["probes"]);
  } catch (const OutputError& e) {
    OutputFailed(e, options, j);
    ok = false;
  }
  // The HDF5 file ends with the summary.
  try {
    if (output) output->Finish(j);
  } catch (const OutputError& e) {
    OutputFailed(e, options, j);
    ok = false;
  }
  run.ok = ok;
  if (!summary_path.empty()) WriteJson(j, summary_path, "outputs.summary");
}

}  // namespace ancf::cli
