// bent_cantilever: the 45-degree bend of Bathe and Bolourchi (1979), also computed by Simo and
// Vu-Quoc (1986): an arc of radius 100 in the x-y plane, clamped at the origin with its tangent
// along +y (centre of curvature (100, 0, 0)), square section 1 x 1, E = 1e7, nu = 0, under a dead
// tip force P along +z, out of its plane (units consistent as in the literature: in, lb, psi).
// One KINSOL statics run per number of elements and load; the tip beside the published
// positions. Each run is a model file built from the options (--dump-model writes the first),
// which the engine builds and runs.

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/analysis/analysis.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/io/model_file.hpp"
#include "engine/io/vtk_writer.hpp"
#include "engine/model/kinematics.hpp"
#include "scenarios/common/cli.hpp"

namespace {

using ancf::Vec3;

// The benchmark's geometry and material [in, psi, lb s^2/in^4].
constexpr double kRadius = 100.0, kAngle = 0.25 * std::numbers::pi, kSide = 1.0;
constexpr double kE = 1e7, kRho = 1.0;

// Published tip positions (x, y, z) under P = 600.
struct Published {
  const char* source;
  double load;
  Vec3 tip;
};
const Published kPublished[] = {{"Bathe and Bolourchi (1979)", 600.0, Vec3(15.9, 47.2, 53.4)},
                                {"Simo and Vu-Quoc (1986)", 600.0, Vec3(15.79, 47.23, 53.37)}};

struct Options {
  ancf::TaperedBeamSpec beam;
  std::vector<int> elements{8, 16, 32};
  std::vector<double> loads{300.0, 450.0, 600.0};
  ancf::StaticSettings statics;
  std::string json_path, csv_path, dump_path, vtk_dir;
  ancf::cli::Verbosity verbosity;

  Options() {
    beam.name = "bend";
    beam.start = Vec3::Zero();
    beam.axis = Vec3::UnitY();
    beam.y_axis = Vec3::UnitX();  // towards the centre: a is the side in the plane of the bend
    beam.shape.kind = ancf::BeamShape::Kind::kArc;
    beam.shape.radius = kRadius;
    beam.shape.angle = kAngle;
    beam.shape.normal = Vec3(0.0, 0.0, -1.0);  // the tangent +y turns towards +x
    beam.section = {kSide, kSide, kSide, kSide};
    beam.material = {kE, 0.0, kRho, 0.0};
    beam.formulation = ancf::Formulation::kEnhanced;
  }
};

struct LoadRun {
  int elements = 0;
  double load = 0.0;
  Vec3 tip_position = Vec3::Zero(), tip_displacement = Vec3::Zero();
  long newton_iterations = 0;
  int load_steps = 0;
  double seconds = 0.0;
  ancf::SolveReport report;
};

std::vector<double> Values(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

void AddOptions(CLI::App& app, Options& o) {
  app.add_option("--elements", o.elements, "[-] numbers of elements, one run each per load (default 8,16,32)")
      ->delimiter(',')
      ->type_name("N[,N...]");
  app.add_option("--load", o.loads, "[lb] tip forces P along +z, one run each (default 300,450,600)")
      ->delimiter(',')
      ->type_name("P[,P...]");
  ancf::cli::AddFormulation(app, o.beam.formulation)->description("continuum or enhanced (default enhanced)");
  ancf::cli::AddTaper(app, o.beam.taper);
  ancf::cli::AddRunsOptions(app, o.statics);
  app.add_option("--json", o.json_path, "JSON results file, - for stdout")->type_name("FILE|-");
  app.add_option("--csv", o.csv_path, "CSV results file, one row per run")->type_name("FILE");
  app.add_option("--vtk", o.vtk_dir,
                 "ParaView output folder: the reference and the solution of each run, "
                 "bent_cantilever_<N>_<P>.pvd (N elements, load P)")
      ->type_name("DIR");
  app.add_option("--dump-model", o.dump_path, "also write the model of the first run as a model file")
      ->type_name("FILE");
  ancf::cli::AddVerbosity(app, o.verbosity);
}

// The bend of one run as a model file: the clamp, the dead tip force, the static settings, and
// probes of the tip and of the clamp's reaction.
ancf::ModelFile ModelOf(const Options& o, int elements, double load, const ancf::StaticSettings& settings) {
  ancf::ModelFile f;
  f.title = "bent_cantilever: the 45-degree bend of Bathe and Bolourchi, " + std::to_string(elements) +
            " elements, tip force " + ancf::FormatNumber(load) + " along +z";
  ancf::TaperedBeamSpec spec = o.beam;
  spec.elements = elements;
  f.materials.push_back({"material", spec.material});
  ancf::BodyEntry body = ancf::BodyEntry::Beam(spec, "material");
  body.has_center = true;
  body.center = Vec3(kRadius, 0.0, 0.0);
  f.bodies.push_back(body);
  ancf::JointEntry clamp;
  clamp.kind = "clamp";
  clamp.name = "root";
  clamp.node = ancf::NodeRef::Start(spec.name);
  f.joints.push_back(clamp);
  const ancf::NodeRef tip = ancf::NodeRef::End(spec.name);
  f.loads.push_back(ancf::LoadEntry::Vector("force", tip, Vec3(0.0, 0.0, load)));
  f.analysis.type = ancf::AnalysisType::kStatic;
  f.analysis.statics = settings;
  f.outputs.probes = {{"position", "tip", tip, ""},
                      {"displacement", "tip_displacement", tip, ""},
                      {"reaction", "root_reaction", ancf::NodeRef::Ground(), "root"}};
  return f;
}

LoadRun Solve(const Options& o, int elements, double load, const ancf::StaticSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  const ancf::ModelFile file = ModelOf(o, elements, load, settings);
  const ancf::BuiltModel built = ancf::BuildModel(file);
  const ancf::Model& model = built.model;
  const int tip = ancf::ResolveNode(model, ancf::NodeRef::End(o.beam.name), "tip");
  const ancf::Assembly assembly(model);
  const ancf::StaticResult result = ancf::RunAnalysis(assembly, file.analysis).statics;
  if (o.verbosity.verbose) {
    std::cerr << "bent_cantilever: " << elements << " elements, P = " << load << ": " << result.report.message << "\n";
  }
  LoadRun run;
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.elements = elements;
  run.load = load;
  run.tip_position = ancf::NodePosition(result.q, tip);
  run.tip_displacement = run.tip_position - ancf::NodePosition(model.reference(), tip);
  run.newton_iterations = result.report.iterations;
  run.load_steps = static_cast<int>(result.steps.size());
  run.report = result.report;
  if (!o.vtk_dir.empty()) {
    ancf::VtkSeries vtk(model, o.vtk_dir,
                        "bent_cantilever_" + std::to_string(elements) + "_" + ancf::FormatNumber(load));
    vtk.Write(0.0, model.reference(), Eigen::VectorXd());
    vtk.Write(result.load_factor, result.q, Eigen::VectorXd());
  }
  return run;
}

nlohmann::json ToJson(const Options& o, const std::vector<LoadRun>& runs, const std::string& status,
                      const std::optional<ancf::SolveReport>& failure) {
  nlohmann::json j;
  j["scenario"] = "bent_cantilever";
  j["input"] = ancf::cli::BeamInputJson(o.beam.taper, o.beam.formulation, kRadius * kAngle, o.beam.section,
                                        o.beam.material, false);
  j["input"].update({{"radius", kRadius},
                     {"angle", kAngle},
                     {"elements", o.elements},
                     {"loads", o.loads},
                     {"load_steps", o.statics.load_steps}});
  j["published"] = nlohmann::json::array();
  for (const Published& p : kPublished) {
    j["published"].push_back({{"source", p.source}, {"load", p.load}, {"tip_position", Values(p.tip)}});
  }
  j["runs"] = nlohmann::json::array();
  for (const LoadRun& r : runs) {
    nlohmann::json run = {{"elements", r.elements},
                          {"load", r.load},
                          {"tip_position", Values(r.tip_position)},
                          {"tip_displacement", Values(r.tip_displacement)},
                          {"newton_iterations", r.newton_iterations},
                          {"load_steps", r.load_steps},
                          {"seconds", r.seconds},
                          {"status", r.report.ok() ? std::string("converged") : ancf::cli::StatusWord(r.report)}};
    if (!r.report.ok()) run["message"] = r.report.message;
    j["runs"].push_back(run);
  }
  j["runs_requested"] = o.elements.size() * o.loads.size();
  ancf::cli::SetOutcome(j, status, failure);
  return j;
}

void PrintTable(const Options& o, const std::vector<LoadRun>& runs) {
  std::cout << "bent_cantilever: 45-degree arc, R = " << kRadius << ", section " << kSide << " x " << kSide
            << ", E = " << kE << ", nu = 0, " << ancf::ToString(o.beam.formulation) << " elements; "
            << "undeformed tip (" << kRadius * (1.0 - std::cos(kAngle)) << ", " << kRadius * std::sin(kAngle)
            << ", 0)\n";
  std::cout << std::setw(8) << "elements" << std::setw(8) << "P" << std::setw(12) << "tip x" << std::setw(12) << "tip y"
            << std::setw(12) << "tip z" << std::setw(8) << "Newton" << std::setw(10) << "time [s]"
            << "  status\n";
  for (const LoadRun& r : runs) {
    std::cout << std::setw(8) << r.elements << std::setw(8) << r.load << std::fixed << std::setprecision(3)
              << std::setw(12) << r.tip_position.x() << std::setw(12) << r.tip_position.y() << std::setw(12)
              << r.tip_position.z() << std::defaultfloat << std::setw(8) << r.newton_iterations << std::setw(10)
              << std::setprecision(3) << r.seconds << "  "
              << (r.report.ok() ? "converged" : ancf::cli::StatusWord(r.report) + ": " + r.report.message) << "\n";
  }
  for (const Published& p : kPublished) {
    std::cout << std::setw(8) << "" << std::setw(8) << p.load << std::fixed << std::setprecision(3) << std::setw(12)
              << p.tip.x() << std::setw(12) << p.tip.y() << std::setw(12) << p.tip.z() << std::defaultfloat << "  "
              << p.source << "\n";
  }
}

// CSV, one row per run, written as soon as its run is done.
constexpr const char* kCsvHeader =
    "elements,load,tip_x,tip_y,tip_z,ux,uy,uz,newton_iterations,load_steps,seconds,status\n";

std::string CsvRowOf(const LoadRun& r) {
  ancf::CsvRow row;
  row << r.elements << r.load << r.tip_position.x() << r.tip_position.y() << r.tip_position.z()
      << r.tip_displacement.x() << r.tip_displacement.y() << r.tip_displacement.z() << r.newton_iterations
      << r.load_steps << r.seconds << (r.report.ok() ? std::string("converged") : ancf::cli::StatusWord(r.report));
  return row.str();
}

int Run(Options& o) {
  ancf::cli::ValidateMeshes(o.beam, o.elements);
  if (o.loads.empty()) throw std::invalid_argument("--load: give at least one load");
  for (double p : o.loads) ancf::RequireParameter(std::isfinite(p), "--load", p, "lb", "finite");
  ancf::Validate(o.statics);
  // Output paths before any work: a bad one is bad input, not a lost run.
  ancf::cli::CheckOutputs({{"--json", o.json_path}, {"--csv", o.csv_path}, {"--dump-model", o.dump_path}}, o.vtk_dir);
  // From here on, a failure of the machinery (memory, a solver's set-up) still writes the summary.
  ancf::cli::SetFailureSummary(o.json_path, "--json", {{"scenario", "bent_cantilever"}});
  ancf::OutputStream csv(o.csv_path, "--csv");
  csv.Write(kCsvHeader);
  if (!o.dump_path.empty()) {
    ancf::SaveModelFile(ModelOf(o, o.elements.front(), o.loads.front(), o.statics), o.dump_path);
  }
  // Runs; the CSV row and the JSON file after each, so that an interrupted invocation keeps the
  // runs done. The wall-time limit is shared: each run gets what is left of it.
  // Run k: mesh k / loads, load k % loads.
  const std::size_t total = o.elements.size() * o.loads.size();
  const auto elements = [&](std::size_t k) { return o.elements[k / o.loads.size()]; };
  const auto load = [&](std::size_t k) { return o.loads[k % o.loads.size()]; };
  ancf::cli::Progress progress("bent_cantilever", o.verbosity);
  std::vector<LoadRun> runs;
  const std::optional<ancf::SolveReport> failure = ancf::cli::RunSequence(
      total, o.statics,
      [&](std::size_t k, const ancf::StaticSettings& settings) {
        runs.push_back(Solve(o, elements(k), load(k), settings));
        return runs.back().report;
      },
      [&](std::size_t k) { return std::to_string(elements(k)) + " elements, P = " + ancf::FormatNumber(load(k)); },
      [&](std::size_t, const std::optional<ancf::SolveReport>& first) {
        csv.Write(CsvRowOf(runs.back()));
        if (!o.json_path.empty() && o.json_path != "-" && runs.size() < total) {
          ancf::cli::WriteJson(ToJson(o, runs, "running", first), o.json_path);
        }
        progress.Update(static_cast<double>(runs.size()) / static_cast<double>(total),
                        std::to_string(runs.size()) + "/" + std::to_string(total) + " runs");
      });
  csv.Close();
  progress.Finish();
  if (!ancf::cli::StdoutTaken({o.json_path, o.csv_path, o.dump_path})) {
    PrintTable(o, runs);
    if (failure)
      std::cout << ancf::cli::StatusWord(*failure) << ": " << failure->message << " (" << failure->flag << ")\n";
  }
  if (!o.json_path.empty()) ancf::cli::WriteJson(ToJson(o, runs, failure ? "failed" : "success", failure), o.json_path);
  return failure ? ancf::cli::kExitSolverFailure : ancf::cli::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The 45-degree bend of Bathe and Bolourchi under an out-of-plane tip force: KINSOL statics",
               "bent_cantilever"};
  ancf::cli::Configure(app);
  Options o;
  AddOptions(app, o);
  return ancf::cli::Run(app, argc, argv, [&]() { return Run(o); });
}
