// clamped_beam: a tapered beam clamped at x = 0 (all coordinates of node 0 fixed) and loaded at
// x = L by a follower moment, a dead force and/or gravity, solved by KINSOL statics for each
// requested number of elements; compares the tip with beam theory (the paper's Fig. 1). Each run
// is a model file built from the options (--dump-model writes the first), which the engine
// builds and runs.

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/analysis/analysis.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/io/model_file.hpp"
#include "engine/io/vtk_writer.hpp"
#include "engine/model/kinematics.hpp"
#include "engine/theory/beam_theory.hpp"
#include "scenarios/common/cli.hpp"

namespace {

using ancf::Vec3;

// A linear tip rotation above this is "large": the elastica is printed instead [rad].
constexpr double kLargeRotation = 0.01;

struct Options {
  ancf::TaperedBeamSpec beam;
  ancf::cli::Verbosity verbosity;
  std::vector<int> elements{1, 2, 4, 8, 16, 32};
  Vec3 moment = Vec3::Zero(), force = Vec3::Zero(), gravity = Vec3::Zero();
  bool has_moment = false, has_force = false, has_gravity = false;
  ancf::StaticSettings statics;
  std::string json_path, csv_path, dump_path, vtk_dir;
  // The load options, to tell whether they were given.
  CLI::Option* moment_option = nullptr;
  CLI::Option* force_option = nullptr;
  CLI::Option* gravity_option = nullptr;
};

struct Reference {
  std::string model = "none";  // elastica, linear-euler-bernoulli, linear-timoshenko, none
  Vec3 tip_displacement = Vec3::Zero();
  Vec3 tip_rotation = Vec3::Zero();
};

struct MeshRun {
  int elements = 0, dofs = 0;
  Vec3 tip_position, tip_displacement, tip_rotation;
  long newton_iterations = 0;
  int load_steps = 0;
  double seconds = 0.0, relative_error = std::nan("");
  double load_factor = 0.0;  // last converged load factor (1 on success)
  ancf::SolveReport report;
  ancf::Stability stability;  // of a converged run
};

std::vector<double> Values(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// Beam theory for the applied tip loads: the elastica for a large pure moment about z, the linear
// Euler-Bernoulli (moment only) or Timoshenko (with force) solution otherwise; none with gravity.
Reference ComputeReference(const Options& o) {
  Reference ref;
  if (o.has_gravity) return ref;
  const ancf::CantileverInput in{o.beam.length, o.beam.section, o.beam.material};
  const bool pure_moment_z = o.force.isZero(0.0) && o.moment.x() == 0.0 && o.moment.y() == 0.0;
  const ancf::CantileverResponse linear = ancf::LinearCantilever(in, o.force, o.moment, !o.force.isZero(0.0));
  if (pure_moment_z && std::abs(linear.tip_rotation.z()) > kLargeRotation) {
    const ancf::CantileverResponse el = ancf::ElasticaEndMoment(in, o.moment.z());
    ref = {"elastica", el.tip_displacement, el.tip_rotation};
  } else {
    ref = {o.force.isZero(0.0) ? "linear-euler-bernoulli" : "linear-timoshenko", linear.tip_displacement,
           linear.tip_rotation};
  }
  return ref;
}

// The cantilever of one run as a model file: the clamp, the tip loads, the static settings, and
// probes of the tip (position, displacement, rotation) and of the clamp's reaction.
ancf::ModelFile ModelOf(const Options& o, int elements, const ancf::StaticSettings& settings) {
  ancf::ModelFile f;
  f.title = "clamped_beam: tapered cantilever, " + std::to_string(elements) + " elements";
  ancf::TaperedBeamSpec spec = o.beam;
  spec.elements = elements;
  f.materials.push_back({"material", spec.material});
  f.bodies.push_back(ancf::BodyEntry::Beam(spec, "material"));
  ancf::JointEntry clamp;
  clamp.kind = "clamp";
  clamp.name = "root";
  clamp.node = ancf::NodeRef::Start(spec.name);
  f.joints.push_back(clamp);
  const ancf::NodeRef tip = ancf::NodeRef::End(spec.name);
  if (o.has_moment) f.loads.push_back(ancf::LoadEntry::Vector("moment", tip, o.moment));
  if (o.has_force) f.loads.push_back(ancf::LoadEntry::Vector("force", tip, o.force));
  if (o.has_gravity) f.loads.push_back(ancf::LoadEntry::Vector("gravity", ancf::NodeRef::Ground(), o.gravity));
  f.analysis.type = ancf::AnalysisType::kStatic;
  f.analysis.statics = settings;
  f.outputs.probes = {{"position", "tip", tip, ""},
                      {"displacement", "tip_displacement", tip, ""},
                      {"rotation", "tip_rotation", tip, ""},
                      {"reaction", "root_reaction", ancf::NodeRef::Ground(), "root"}};
  return f;
}

MeshRun Solve(const Options& o, int elements, const Reference& ref, const ancf::StaticSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  const ancf::ModelFile file = ModelOf(o, elements, settings);
  const ancf::BuiltModel built = ancf::BuildModel(file);
  const ancf::Model& model = built.model;
  const int tip = ancf::ResolveNode(model, ancf::NodeRef::End(o.beam.name), "tip");
  const ancf::Assembly assembly(model);
  const ancf::AnalysisResult analysis = ancf::RunAnalysis(assembly, file.analysis);
  const ancf::StaticResult& result = analysis.statics;
  if (o.verbosity.verbose) {
    std::cerr << "clamped_beam: " << elements << " elements: " << result.report.message << "\n";
    for (const ancf::LoadStep& step : result.steps) {
      std::cerr << "  load factor " << step.load_factor << ": " << step.iterations << " Newton iterations, residual "
                << step.residual_norm << "\n";
    }
  }
  MeshRun run;
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.elements = elements;
  run.dofs = model.num_dofs();
  run.tip_position = ancf::NodePosition(result.q, tip);
  run.tip_displacement = run.tip_position - ancf::NodePosition(model.reference(), tip);
  run.tip_rotation = ancf::NodeRotation(result.q, model.reference(), tip);
  run.newton_iterations = result.report.iterations;
  run.load_steps = static_cast<int>(result.steps.size());
  run.load_factor = result.load_factor;
  // ParaView: frame 0 the reference (load factor 0), frame 1 the solution (load factor reached).
  if (!o.vtk_dir.empty()) {
    ancf::VtkSeries vtk(model, o.vtk_dir, "clamped_beam_" + std::to_string(elements));
    vtk.Write(0.0, model.reference(), Eigen::VectorXd());
    vtk.Write(result.load_factor, result.q, Eigen::VectorXd());
  }
  run.report = result.report;
  run.stability = analysis.stability;
  // The error against the reference only for a converged run (a failed one stopped short).
  if (run.report.ok() && ref.model != "none" && ref.tip_displacement.norm() > 0.0) {
    run.relative_error = (run.tip_displacement - ref.tip_displacement).norm() / ref.tip_displacement.norm();
  }
  return run;
}

void PrintTable(const Options& o, const Reference& ref, const std::vector<MeshRun>& runs) {
  std::cout << "clamped_beam: taper " << ancf::ToString(o.beam.taper) << ", L = " << o.beam.length << " m, section "
            << o.beam.section.a0 << " x " << o.beam.section.b0 << " -> " << o.beam.section.a1 << " x "
            << o.beam.section.b1 << " m, E = " << o.beam.material.E << " Pa, nu = " << o.beam.material.nu << "\n";
  std::cout << "reference (" << ref.model << "): tip displacement (" << ref.tip_displacement.x() << ", "
            << ref.tip_displacement.y() << ", " << ref.tip_displacement.z() << ") m, rotation (" << ref.tip_rotation.x()
            << ", " << ref.tip_rotation.y() << ", " << ref.tip_rotation.z() << ") rad\n";
  std::cout << std::setw(8) << "elements" << std::setw(7) << "DOFs" << std::setw(14) << "ux [m]" << std::setw(14)
            << "uy [m]" << std::setw(14) << "uz [m]" << std::setw(12) << "rot [rad]" << std::setw(12) << "rel. error"
            << std::setw(8) << "Newton" << std::setw(10) << "time [s]"
            << "  status\n";
  for (const MeshRun& r : runs) {
    // Relative error to 3 digits, "-" without a reference.
    std::ostringstream relative;
    if (std::isfinite(r.relative_error)) {
      relative << std::setprecision(3) << r.relative_error;
    } else {
      relative << "-";
    }
    std::cout << std::setw(8) << r.elements << std::setw(7) << r.dofs << std::setw(14) << std::setprecision(6)
              << r.tip_displacement.x() << std::setw(14) << r.tip_displacement.y() << std::setw(14)
              << r.tip_displacement.z() << std::setw(12) << r.tip_rotation.norm() << std::setw(12) << relative.str()
              << std::setw(8) << r.newton_iterations << std::setw(10) << std::setprecision(3) << r.seconds << "  "
              << (r.report.ok() ? (r.stability.checked && !r.stability.stable ? "converged, UNSTABLE" : "converged")
                                : ancf::cli::StatusWord(r.report) + ": " + r.report.message)
              << "\n";
  }
}

// The summary; status "running" while runs are still to come (the file is rewritten after each
// run), then "success" or "failed" with the reason and flag of the first failure.
nlohmann::json ToJson(const Options& o, const Reference& ref, const std::vector<MeshRun>& runs,
                      const std::string& status, const std::optional<ancf::SolveReport>& failure) {
  nlohmann::json j;
  j["scenario"] = "clamped_beam";
  j["input"] =
      ancf::cli::BeamInputJson(o.beam.taper, o.beam.formulation, o.beam.length, o.beam.section, o.beam.material, false);
  j["input"].update(
      {{"elements", o.elements},
       {"moment", Values(o.has_moment ? o.moment : Vec3::Zero())},
       {"force", Values(o.has_force ? o.force : Vec3::Zero())},
       {"gravity", Values(o.has_gravity ? o.gravity : Vec3::Zero())},
       {"load_steps", o.statics.load_steps},
       {"max_iterations", o.statics.max_iterations},
       {"max_steps", o.statics.max_steps},
       {"max_seconds", std::isfinite(o.statics.max_seconds) ? nlohmann::json(o.statics.max_seconds) : nlohmann::json()},
       {"quadrature", {o.beam.quadrature.nx, o.beam.quadrature.ny, o.beam.quadrature.nz}}});
  j["reference"] = {{"model", ref.model},
                    {"tip_displacement", Values(ref.tip_displacement)},
                    {"tip_rotation", Values(ref.tip_rotation)}};
  j["runs"] = nlohmann::json::array();
  for (const MeshRun& r : runs) {
    nlohmann::json run = {{"elements", r.elements},
                          {"dofs", r.dofs},
                          {"tip_position", Values(r.tip_position)},
                          {"tip_displacement", Values(r.tip_displacement)},
                          {"tip_rotation", Values(r.tip_rotation)},
                          {"newton_iterations", r.newton_iterations},
                          {"load_steps", r.load_steps},
                          {"load_factor", r.load_factor},
                          {"seconds", r.seconds},
                          {"status", r.report.ok() ? std::string("converged") : ancf::cli::StatusWord(r.report)},
                          {"flag", r.report.flag}};
    run["stable"] = r.stability.checked ? nlohmann::json(r.stability.stable) : nlohmann::json();
    run["negative_eigenvalues"] =
        r.stability.checked ? nlohmann::json(r.stability.negative_eigenvalues) : nlohmann::json();
    run["relative_error"] = std::isfinite(r.relative_error) ? nlohmann::json(r.relative_error) : nlohmann::json();
    if (!r.report.ok()) run["message"] = r.report.message;
    j["runs"].push_back(run);
  }
  j["runs_requested"] = o.elements.size();
  ancf::cli::SetOutcome(j, status, failure);
  return j;
}

// CSV, one row per run, each flushed as soon as its run is done.
constexpr const char* kCsvHeader =
    "elements,dofs,tip_x,tip_y,tip_z,ux,uy,uz,rx,ry,rz,relative_error,newton_iterations,load_steps,seconds,status\n";

std::string CsvRowOf(const MeshRun& r) {
  ancf::CsvRow row;
  row << r.elements << r.dofs << r.tip_position.x() << r.tip_position.y() << r.tip_position.z()
      << r.tip_displacement.x() << r.tip_displacement.y() << r.tip_displacement.z() << r.tip_rotation.x()
      << r.tip_rotation.y() << r.tip_rotation.z()
      << (std::isfinite(r.relative_error) ? ancf::FormatNumber(r.relative_error) : "") << r.newton_iterations
      << r.load_steps << r.seconds << (r.report.ok() ? std::string("converged") : ancf::cli::StatusWord(r.report));
  return row.str();
}

// The options, with the tip loads' presence recorded by Run.
void AddOptions(CLI::App& app, Options& o) {
  o.beam.name = "beam";
  o.beam.material.nu = 0.0;
  ancf::cli::AddTaper(app, o.beam.taper);
  ancf::cli::AddFormulation(app, o.beam.formulation);
  app.add_option("--elements", o.elements, "[-] numbers of elements, one run each (default 1,2,4,8,16,32)")
      ->delimiter(',')
      ->type_name("N[,N...]");
  ancf::cli::AddNumber(app, "--length", o.beam.length, "m", "beam length");
  ancf::cli::AddSection(app, o.beam.section);
  ancf::cli::AddMaterial(app, o.beam.material, false);
  ancf::cli::AddQuadrature(app, o.beam.quadrature);
  o.moment_option = ancf::cli::AddVector3(app, "--moment", o.moment, "N m", "follower moment at the tip");
  o.force_option = ancf::cli::AddVector3(app, "--force", o.force, "N", "dead force at the tip");
  o.gravity_option = ancf::cli::AddVector3(app, "--gravity", o.gravity, "m/s2", "gravitational acceleration");
  ancf::cli::AddRunsOptions(app, o.statics);
  app.add_option("--json", o.json_path, "JSON results file, - for stdout")->type_name("FILE|-");
  app.add_option("--csv", o.csv_path, "CSV results file, one row per run")->type_name("FILE");
  ancf::cli::AddVerbosity(app, o.verbosity);
  app.add_option("--vtk", o.vtk_dir,
                 "ParaView output folder: the reference and the solution of each run, "
                 "clamped_beam_<N>.pvd (N elements)")
      ->type_name("DIR");
  app.add_option("--dump-model", o.dump_path, "also write the model of the first --elements count as a model file")
      ->type_name("FILE");
  o.moment_option->description("[N m] follower moment at the tip as x,y,z (default 0,0,1000 when no load is given)");
}

int Run(Options& o) {
  o.has_moment = o.moment_option->count() > 0;
  o.has_force = o.force_option->count() > 0;
  o.has_gravity = o.gravity_option->count() > 0;
  if (!o.has_moment && !o.has_force && !o.has_gravity) {
    o.moment = Vec3(0.0, 0.0, 1000.0);
    o.has_moment = true;
  }
  ancf::cli::ValidateMeshes(o.beam, o.elements);
  ancf::Validate(o.statics);
  // Output paths before any work: a bad one is bad input, not a lost run.
  ancf::cli::CheckOutputs({{"--json", o.json_path}, {"--csv", o.csv_path}, {"--dump-model", o.dump_path}}, o.vtk_dir);
  // From here on, a failure of the machinery (memory, a solver's set-up) still writes the summary.
  ancf::cli::SetFailureSummary(o.json_path, "--json", {{"scenario", "clamped_beam"}});
  ancf::OutputStream csv(o.csv_path, "--csv");
  csv.Write(kCsvHeader);
  if (!o.dump_path.empty()) ancf::SaveModelFile(ModelOf(o, o.elements.front(), o.statics), o.dump_path);
  const Reference ref = ComputeReference(o);
  // Runs; the CSV row and the JSON file after each, so that an interrupted invocation keeps
  // the runs done. The wall-time limit is shared: each run gets what is left of it.
  ancf::cli::Progress progress("clamped_beam", o.verbosity);
  std::vector<MeshRun> runs;
  const std::size_t total = o.elements.size();
  const std::optional<ancf::SolveReport> failure = ancf::cli::RunSequence(
      total, o.statics,
      [&](std::size_t k, const ancf::StaticSettings& settings) {
        runs.push_back(Solve(o, o.elements[k], ref, settings));
        return runs.back().report;
      },
      [&](std::size_t k) { return std::to_string(o.elements[k]) + " elements"; },
      [&](std::size_t, const std::optional<ancf::SolveReport>& first) {
        csv.Write(CsvRowOf(runs.back()));
        if (!o.json_path.empty() && o.json_path != "-" && runs.size() < total) {
          ancf::cli::WriteJson(ToJson(o, ref, runs, "running", first), o.json_path);
        }
        progress.Update(static_cast<double>(runs.size()) / static_cast<double>(total),
                        std::to_string(runs.size()) + "/" + std::to_string(total) + " runs");
      });
  csv.Close();
  progress.Finish();
  for (const MeshRun& r : runs) {
    if (r.stability.checked && !r.stability.stable) {
      std::cerr << "clamped_beam: warning: " << r.elements << " elements: the equilibrium is unstable ("
                << r.stability.negative_eigenvalues << " negative eigenvalues of the constrained tangent)\n";
    }
  }
  if (!ancf::cli::StdoutTaken({o.json_path, o.csv_path, o.dump_path})) {
    PrintTable(o, ref, runs);
    if (failure)
      std::cout << ancf::cli::StatusWord(*failure) << ": " << failure->message << " (" << failure->flag << ")\n";
  }
  if (!o.json_path.empty())
    ancf::cli::WriteJson(ToJson(o, ref, runs, failure ? "failed" : "success", failure), o.json_path);
  return failure ? ancf::cli::kExitSolverFailure : ancf::cli::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Tapered cantilever under tip loads: KINSOL statics against beam theory", "clamped_beam"};
  ancf::cli::Configure(app);
  Options o;
  AddOptions(app, o);
  return ancf::cli::Run(app, argc, argv, [&]() { return Run(o); });
}
