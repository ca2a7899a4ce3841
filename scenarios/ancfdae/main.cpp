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

#include "engine/assembly/assembly.hpp"
#include "engine/assembly/constraint_rank.hpp"
#include "engine/io/model_file.hpp"
#include "engine/io/vtk_writer.hpp"
#include "engine/model/dofs.hpp"
#include "engine/model/kinematics.hpp"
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

// Redundant or conflicting constraints at the configuration where the analysis starts (the
// reference at t0, or at the static load time), prefixed by the path: bad input for both
// `validate` and `run`, found before any solver starts.
void CheckConstraints(const ancf::ModelFile& file, const ancf::Assembly& assembly, const std::string& path) {
  const ancf::AnalysisEntry& a = file.analysis;
  const ancf::Instant at = a.type == ancf::AnalysisEntry::Type::kDynamic ? ancf::Instant{a.dynamic.t0, 1.0}
                                                                        : ancf::Instant{a.statics.time, 0.0};
  try {
    ancf::CheckConstraintRank(assembly, at, assembly.model().reference());
  } catch (const std::invalid_argument& e) {
    std::string message = path;
    message += ": ";
    message += e.what();
    throw std::invalid_argument(message);
  }
}

// Bounds given on the command line, overriding the model file's (unset: keep the file's).
struct Bounds {
  long max_steps = 0;
  double max_seconds = std::numeric_limits<double>::quiet_NaN();
  int max_iterations = 0;

  // Into the analysis: statics (static, and the prestress of modal) or the integrator.
  void Apply(ancf::AnalysisEntry& a) const {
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

// The configuration the probes read: coordinates, velocities, multipliers and the instant.
struct Snapshot {
  double t = 0.0;  // time or load factor, the first CSV column
  const Eigen::VectorXd* q = nullptr;
  const Eigen::VectorXd* v = nullptr;  // null outside dynamics
  const Eigen::VectorXd* lambda = nullptr;
  ancf::Instant at;
  double kinetic = 0.0;  // [J]
};

// The CSV probes of a model file: column names and the values of one snapshot.
class Probes {
 public:
  Probes(const ancf::ModelFile& file, const ancf::BuiltModel& built, const ancf::Assembly& assembly)
      : file_(file), built_(built), assembly_(assembly) {}

  std::vector<std::string> Columns(int p) const {
    const ancf::ProbeEntry& probe = file_.outputs.probes[static_cast<std::size_t>(p)];
    const std::string name = ancf::ProbeName(probe, p);
    std::vector<std::string> suffixes;
    if (probe.type == ancf::ProbeEntry::Type::kEnergy) {
      suffixes = {"kinetic", "potential", "elastic", "total"};
    } else if (probe.type == ancf::ProbeEntry::Type::kReaction) {
      const int c = built_.probe_constraint[static_cast<std::size_t>(p)];
      for (int i = 0; i < built_.model.constraints()[static_cast<std::size_t>(c)]->size(); ++i) {
        suffixes.push_back(std::to_string(i));
      }
    } else {
      suffixes = {"x", "y", "z"};
    }
    std::vector<std::string> columns;
    for (const std::string& s : suffixes) columns.push_back(name + "_" + s);
    return columns;
  }

  std::vector<double> Values(int p, const Snapshot& s) const {
    const ancf::ProbeEntry& probe = file_.outputs.probes[static_cast<std::size_t>(p)];
    const int node = built_.probe_node[static_cast<std::size_t>(p)];
    const Eigen::VectorXd& q0 = built_.model.reference();
    ancf::Vec3 v = ancf::Vec3::Zero();
    switch (probe.type) {
      case ancf::ProbeEntry::Type::kPosition: v = ancf::NodePosition(*s.q, node); break;
      case ancf::ProbeEntry::Type::kDisplacement: v = ancf::NodePosition(*s.q, node) - ancf::NodePosition(q0, node); break;
      case ancf::ProbeEntry::Type::kRotation: v = ancf::NodeRotation(*s.q, q0, node); break;
      case ancf::ProbeEntry::Type::kVelocity: v = s.v->segment<3>(ancf::NodeDof(node, ancf::kPosition)); break;
      case ancf::ProbeEntry::Type::kReaction: {
        const int c = built_.probe_constraint[static_cast<std::size_t>(p)];
        const int size = built_.model.constraints()[static_cast<std::size_t>(c)]->size();
        const Eigen::VectorXd lambda = s.lambda->segment(assembly_.constraint_offset(c), size);
        return std::vector<double>(lambda.data(), lambda.data() + lambda.size());
      }
      case ancf::ProbeEntry::Type::kEnergy: {
        const double potential = assembly_.GravityPotential(s.at, *s.q);
        const double elastic = assembly_.StrainEnergy(*s.q);
        return {s.kinetic, potential, elastic, s.kinetic + potential + elastic};
      }
    }
    return {v.x(), v.y(), v.z()};
  }

  int size() const { return static_cast<int>(file_.outputs.probes.size()); }

 private:
  const ancf::ModelFile& file_;
  const ancf::BuiltModel& built_;
  const ancf::Assembly& assembly_;
};

// CSV of the probes (one row per snapshot, flushed) and their last values for the summary.
class ProbeOutput {
 public:
  ProbeOutput(const Probes& probes, const std::filesystem::path& path, const std::string& first_column)
      : probes_(probes) {
    if (probes.size() == 0) return;
    csv_.open(path);
    if (!csv_) throw std::invalid_argument(path.string() + ": cannot open the file for writing");
    csv_ << first_column;
    for (int p = 0; p < probes.size(); ++p) {
      for (const std::string& c : probes.Columns(p)) csv_ << "," << c;
    }
    csv_ << "\n" << std::setprecision(17);
  }

  void Write(const Snapshot& s) {
    if (probes_.size() == 0) return;
    csv_ << s.t;
    last_.clear();
    for (int p = 0; p < probes_.size(); ++p) {
      last_.push_back(probes_.Values(p, s));
      for (double value : last_.back()) csv_ << "," << value;
    }
    csv_ << "\n" << std::flush;
  }

  // {name: [values]} of the last snapshot written.
  json Last(const ancf::ModelFile& file) const {
    json j = json::object();
    for (std::size_t p = 0; p < last_.size(); ++p) {
      j[ancf::ProbeName(file.outputs.probes[p], static_cast<int>(p))] = last_[p];
    }
    return j;
  }

 private:
  const Probes& probes_;
  std::ofstream csv_;
  std::vector<std::vector<double>> last_;
};

json ReportJson(const ancf::SolveReport& r) {
  return {{"status", r.ok() ? "success" : "failed"}, {"message", r.message}, {"flag", r.flag},
          {"iterations", r.iterations}};
}

void PrintProbes(const json& probes) {
  for (auto it = probes.begin(); it != probes.end(); ++it) {
    std::cout << "  " << it.key() << ":";
    for (const json& v : it.value()) std::cout << " " << std::setprecision(6) << v.get<double>();
    std::cout << "\n";
  }
}

int RunModel(const std::string& path, const std::string& out_dir, const Bounds& bounds,
             const ancf::cli::Verbosity& verbosity) {
  ancf::ModelFile file = Load(path);
  bounds.Apply(file.analysis);
  const ancf::BuiltModel built = Build(file, path);
  const ancf::Model& model = built.model;
  const ancf::Assembly assembly(model);
  CheckConstraints(file, assembly, path);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::invalid_argument("--out " + out_dir + ": cannot create the folder: " + ec.message());
  const std::filesystem::path dir(out_dir);
  // The summary's path before any work: a bad one is bad input, not a lost run.
  const std::string summary_path = (dir / file.outputs.summary).string();
  ancf::cli::CheckWritable(summary_path, "outputs.summary");
  const Probes probes(file, built, assembly);
  const ancf::AnalysisEntry& a = file.analysis;

  json j;
  j["model"] = path;
  j["title"] = file.title;
  j["bodies"] = model.bodies().size();
  j["nodes"] = model.num_nodes();
  j["dofs"] = model.num_dofs();
  j["constraints"] = model.constraints().size();
  bool ok = true;
  if (a.type == ancf::AnalysisEntry::Type::kStatic) {
    // Statics: one probe row at the last converged load factor.
    j["analysis"] = "static";
    ProbeOutput out(probes, dir / file.outputs.csv, "load_factor");
    const ancf::StaticResult r = ancf::SolveStatics(assembly, a.statics);
    const Snapshot s{r.load_factor, &r.q, nullptr, &r.lambda, {a.statics.time, r.load_factor}, 0.0};
    out.Write(s);
    // ParaView: the reference (load factor 0) and the solution.
    if (!file.outputs.vtk.empty()) {
      ancf::VtkSeries vtk(model, dir / file.outputs.vtk, "static");
      vtk.Write(0.0, model.reference(), Eigen::VectorXd());
      vtk.Write(r.load_factor, r.q, Eigen::VectorXd());
    }
    ok = r.report.ok();
    j["report"] = ReportJson(r.report);
    j["load_factor"] = r.load_factor;
    j["load_steps"] = r.steps.size();
    j["newton_iterations"] = r.report.iterations;
    j["probes"] = out.Last(file);
    std::cout << "ancfdae: static, " << (ok ? "converged" : "failed: " + r.report.message) << ", load factor "
              << r.load_factor << ", " << r.report.iterations << " Newton iterations in " << r.steps.size()
              << " load steps\n";
  } else if (a.type == ancf::AnalysisEntry::Type::kDynamic) {
    // Dynamics: one probe row per output sample, streamed.
    j["analysis"] = "dynamic";
    j["integrator"] = a.integrator;
    ancf::DynamicSettings dyn = a.dynamic;
    ancf::Validate(dyn, model.num_dofs());
    ProbeOutput out(probes, dir / file.outputs.csv, "t");
    std::unique_ptr<ancf::VtkSeries> vtk;
    if (!file.outputs.vtk.empty()) vtk = std::make_unique<ancf::VtkSeries>(model, dir / file.outputs.vtk, "dynamic");
    auto on_sample = [&](const ancf::Sample& sample) {
      out.Write({sample.t, &sample.q, &sample.v, &sample.lambda, {sample.t, 1.0}, sample.kinetic});
      if (vtk) vtk->Write(sample.t, sample.q, sample.v);
      if (verbosity.progress()) {
        std::cerr << "\rancfdae: " << std::fixed << std::setprecision(1)
                  << 100.0 * (sample.t - dyn.t0) / (dyn.t_end - dyn.t0) << " %  t = " << std::setprecision(4)
                  << sample.t << " s   " << std::defaultfloat << std::flush;
      }
    };
    const ancf::Trajectory traj = a.integrator == "ida" ? ancf::IntegrateIda(assembly, dyn, a.ida, on_sample)
                                                        : ancf::IntegrateGeneralizedAlpha(assembly, dyn, a.alpha, on_sample);
    if (verbosity.progress()) std::cerr << "\r" << std::string(50, ' ') << "\r" << std::flush;
    ok = traj.report.ok();
    j["report"] = ReportJson(traj.report);
    j["t_reached"] = traj.t_reached;
    j["samples"] = traj.samples.size();
    j["stats"] = ancf::cli::StatsJson(traj.stats);
    j["final_time"] = traj.samples.empty() ? 0.0 : traj.samples.back().t;
    j["probes"] = out.Last(file);
    std::cout << "ancfdae: dynamic (" << a.integrator << "), " << (ok ? "success" : "failed: " + traj.report.message)
              << ", t = " << j["final_time"].get<double>() << " s, " << traj.stats.steps << " steps, "
              << traj.stats.newton_iterations << " Newton iterations\n";
  } else {
    // Modes about the reference, or about the static equilibrium under the loads (prestress).
    j["analysis"] = "modal";
    ProbeOutput out(probes, dir / file.outputs.csv, "load_factor");
    Eigen::VectorXd q = model.reference(), lambda = Eigen::VectorXd::Zero(assembly.num_lambda());
    double load_factor = 0.0;
    if (a.prestress) {
      const ancf::StaticResult r = ancf::SolveStatics(assembly, a.statics);
      ok = r.report.ok();
      j["prestress"] = ReportJson(r.report);
      j["prestress"]["load_factor"] = r.load_factor;
      q = r.q;
      lambda = r.lambda;
      load_factor = r.load_factor;
      std::cout << "ancfdae: prestress " << (ok ? "converged" : "failed: " + r.report.message) << ", "
                << r.report.iterations << " Newton iterations\n";
    }
    out.Write({load_factor, &q, nullptr, &lambda, {a.statics.time, load_factor}, 0.0});
    j["probes"] = out.Last(file);
    if (ok) {
      const ancf::ModalResult r = ancf::ComputeModes(assembly, q, lambda, a.modal);
      ok = r.report.ok();
      if (!file.outputs.vtk.empty()) ancf::WriteModeShapes(model, r, dir / file.outputs.vtk, "modal");
      j["report"] = ReportJson(r.report);
      j["modes"] = json::array();
      std::cout << "ancfdae: modal (" << r.report.message << ")\n  index  kind          f [Hz]\n";
      for (const ancf::Mode& m : r.modes) {
        j["modes"].push_back({{"index", m.index}, {"kind", std::string(ancf::ToString(m.kind))}, {"frequency_hz", m.frequency_hz},
                              {"omega_rad_s", m.omega_rad_s},
                              {"energy_split", {{"axial", m.energy_split.axial}, {"bending_y", m.energy_split.bending_y},
                                                {"bending_z", m.energy_split.bending_z},
                                                {"torsion", m.energy_split.torsion}}}});
        std::cout << std::setw(7) << m.index << "  " << std::left << std::setw(10) << ancf::ToString(m.kind) << std::right
                  << std::setw(12) << std::setprecision(6) << m.frequency_hz << "\n";
      }
    } else {
      j["report"] = j["prestress"];
    }
  }
  j["status"] = ok ? "success" : "failed";
  j["reason"] = ok ? json() : j["report"]["message"];
  j["flag"] = j["report"]["flag"];
  // --verbose: the solver's report and statistics.
  if (verbosity.verbose) {
    std::cerr << "ancfdae: report " << j["report"].dump();
    if (j.contains("stats")) std::cerr << ", stats " << j["stats"].dump();
    std::cerr << "\n";
  }
  PrintProbes(j["probes"]);
  ancf::cli::WriteJson(j, summary_path, "outputs.summary");
  return ok ? ancf::cli::kExitSuccess : ancf::cli::kExitSolverFailure;
}

int ValidateModel(const std::string& path) {
  const ancf::ModelFile file = Load(path);
  const ancf::BuiltModel built = Build(file, path);
  const ancf::Assembly assembly(built.model);
  CheckConstraints(file, assembly, path);
  std::cout << path << ": valid (" << built.model.bodies().size() << " bodies, " << built.model.num_nodes()
            << " nodes, " << built.model.constraints().size() << " constraints)\n";
  return ancf::cli::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Run or check a model file (format: docs/model-format.md)", "ancfdae"};
  ancf::cli::Configure(app);
  app.require_subcommand(1);
  std::string run_path, validate_path, out_dir = ".";
  CLI::App* run = app.add_subcommand("run", "run the model's analysis; write its JSON summary and CSV probes into --out");
  run->add_option("MODEL", run_path, "model file")->required()->type_name("MODEL.json");
  run->add_option("--out", out_dir, "output folder, created when missing (default .)")->type_name("DIR");
  ancf::cli::Verbosity verbosity;
  ancf::cli::AddVerbosity(*run, verbosity);
  Bounds bounds;
  ancf::cli::AddMaxSteps(*run, bounds.max_steps, "steps: time steps (dynamic) or load-step attempts (static, prestress)")
      ->description("[-] at most this many time steps (dynamic) or load-step attempts (static, prestress); "
                    "overrides the file's max_steps (default the file's)");
  ancf::cli::AddMaxSeconds(*run, bounds.max_seconds)
      ->description("[s] wall-time limit of the analysis; overrides the file's max_seconds (default the file's)");
  ancf::cli::AddMaxIterations(*run, bounds.max_iterations, "")
      ->description("[-] Newton iterations per step or load step; overrides the file's max_iterations (default "
                    "the file's)");
  CLI::App* validate = app.add_subcommand("validate", "read, check and build the model without running it");
  validate->add_option("MODEL", validate_path, "model file")->required()->type_name("MODEL.json");
  return ancf::cli::Run(app, argc, argv, [&]() {
    return validate->parsed() ? ValidateModel(validate_path) : RunModel(run_path, out_dir, bounds, verbosity);
  });
}
