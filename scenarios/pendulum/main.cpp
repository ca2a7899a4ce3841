// pendulum: the paper's dynamic example, a tapered beam pinned at x = 0 (the a0 end) by a
// spherical joint to ground, released from rest lying along +x under gravity; integrated by
// IDA (GGL index 2) or the built-in generalized-alpha / Newmark / HHT stepper. The options
// become a model file (written by --dump-model), which the engine builds and runs.

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "engine/analysis/analysis.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/io/model_file.hpp"
#include "engine/io/vtk_writer.hpp"
#include "engine/model/kinematics.hpp"
#include "scenarios/common/cli.hpp"
#include "scenarios/common/runner.hpp"

namespace {

using ancf::Vec3;

std::vector<double> Values(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// Angle of the chord from the pin to the tip below the horizontal [rad] (gravity along -y),
// continuous over the swing: in (-pi/2, 3 pi/2], so passing the far horizontal does not wrap.
double ChordAngle(const Vec3& pin, const Vec3& tip) {
  const double a = std::atan2(-(tip.y() - pin.y()), tip.x() - pin.x());
  return a < -0.5 * std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

struct Options {
  ancf::TaperedBeamSpec beam;
  Vec3 gravity = Vec3(0.0, -9.81, 0.0);
  ancf::Analysis analysis;
  std::string integrator = "ida", linear_solver = "auto", newton;
  double atol = std::nan("");
  int max_iterations = 0;  // 0: the integrator's default
  std::string csv_path, json_path, dump_path, vtk_dir, hdf5_path;
  ancf::cli::CheckpointOptions checkpoint;
  ancf::cli::Verbosity verbosity;

  Options() {
    beam.name = "pendulum";
    beam.elements = 4;
    analysis.type = ancf::AnalysisType::kDynamic;
    analysis.dynamic.t_end = 2.0;
    analysis.dynamic.output_dt = 0.01;
    newton = std::string(ancf::ToString(analysis.alpha.newton));
  }
};

void AddOptions(CLI::App& app, Options& o) {
  ancf::Analysis& a = o.analysis;
  app.add_option("--integrator", o.integrator, "ida, generalized-alpha, newmark or hht (default ida)")
      ->type_name("NAME");
  ancf::cli::AddTaper(app, o.beam.taper);
  ancf::cli::AddFormulation(app, o.beam.formulation);
  app.add_option("--elements", o.beam.elements, "[-] number of elements (default 4)")->type_name("N");
  ancf::cli::AddNumber(app, "--length", o.beam.length, "m", "beam length");
  ancf::cli::AddSection(app, o.beam.section);
  ancf::cli::AddMaterial(app, o.beam.material, true);
  ancf::cli::AddQuadrature(app, o.beam.quadrature);
  ancf::cli::AddVector3(app, "--gravity", o.gravity, "m/s2", "gravitational acceleration");
  ancf::cli::AddTimeOptions(app, a);
  ancf::cli::AddNumber(app, "--atol", o.atol, "",
                       "IDA absolute tolerance for every variable (default derived per class)");
  ancf::cli::AddNumber(app, "--min-step", a.ida.min_step, "s",
                       "IDA's smallest step: below it the run fails instead of crawling (0 = none)");
  app.add_option("--max-order", a.ida.max_order, "[-] IDA maximum BDF order 1-5 (default 2)");
  app.add_option("--linear-solver", o.linear_solver, "IDA linear solver: auto, dense or klu (default auto)")
      ->type_name("NAME");
  ancf::cli::AddNumber(app, "--rho-inf", a.alpha.rho_inf, "", "generalized-alpha spectral radius at infinity");
  ancf::cli::AddNumber(app, "--alpha", a.alpha.alpha, "", "HHT alpha in [-1/3, 0]");
  ancf::cli::AddMaxIterations(app, o.max_iterations, "per step")
      ->description("[-] Newton iterations per step (default " + std::to_string(a.alpha.max_iterations) +
                    " for the built-in stepper, " + std::to_string(a.ida.max_iterations) + " for IDA)");
  app.add_option("--newton", o.newton,
                 "built-in stepper's Newton matrix: full (every iteration), per-step (first iteration of each step) "
                 "or reuse (across steps while it converges fast) (default " +
                     o.newton + ")")
      ->type_name("NAME");
  ancf::cli::AddMaxSteps(app, a.dynamic.max_steps, "time steps over the run");
  ancf::cli::AddMaxSeconds(app, a.dynamic.max_seconds);
  app.add_option("--csv", o.csv_path, "CSV time series (one row per output time)")->type_name("FILE");
  ancf::cli::AddHdf5Option(app, o.hdf5_path);
  app.add_option("--json", o.json_path, "JSON summary, - for stdout")->type_name("FILE|-");
  ancf::cli::AddVerbosity(app, o.verbosity);
  app.add_option("--vtk", o.vtk_dir, "ParaView output folder: pendulum_<k>.vtu per output time and pendulum.pvd")
      ->type_name("DIR");
  app.add_option("--dump-model", o.dump_path, "also write the model and its settings as a model file")
      ->type_name("FILE");
  ancf::cli::AddCheckpointOptions(app, o.checkpoint, true);
}

// The names given on the command line into the analysis, checked by the engine.
void Resolve(Options& o) {
  ancf::Analysis& a = o.analysis;
  a.integrator = ancf::ParseIntegrator(o.integrator, "--integrator");
  a.alpha.newton = ancf::ParseNewtonUpdate(o.newton, "--newton");
  a.ida.linear_solver = ancf::ParseIdaLinearSolver(o.linear_solver, "--linear-solver");
  a.ida.atol = o.atol;
  if (o.max_iterations > 0)
    (a.integrator == ancf::Integrator::kIda ? a.ida.max_iterations : a.alpha.max_iterations) = o.max_iterations;
  ancf::cli::CheckStepFitsRun(a);
  ancf::Validate(o.beam);
  a.dynamic.started = ancf::cli::Started();  // --max-seconds counts the model build too
  a.dynamic.keep_samples = false;            // streamed to the writers as they come
  if (o.verbosity.verbose) a.dynamic.log = ancf::cli::StderrLog("pendulum");
  ancf::Validate(a);
}

// The pendulum as a model file: the beam pinned at its start, gravity, the analysis, and probes
// of the tip (position, velocity), the energies and the pin's reaction for `ancfdae run`.
ancf::ModelFile ModelOf(const Options& o) {
  ancf::ModelFile f;
  f.title = "pendulum: tapered beam pinned at x = 0, released horizontal under gravity";
  f.materials.push_back({"material", o.beam.material});
  f.bodies.push_back(ancf::BodyEntry::Beam(o.beam, "material"));
  ancf::JointEntry pin;
  pin.kind = "spherical";
  pin.name = "pin";
  pin.node = ancf::NodeRef::Start(o.beam.name);
  f.joints.push_back(pin);
  f.loads.push_back(ancf::LoadEntry::Vector("gravity", ancf::NodeRef::Ground(), o.gravity));
  f.analysis = o.analysis;
  const ancf::NodeRef tip = ancf::NodeRef::End(o.beam.name);
  f.outputs.probes = {{"position", "tip", tip, ""},
                      {"velocity", "tip_velocity", tip, ""},
                      {"energy", "energy", ancf::NodeRef::Ground(), ""},
                      {"reaction", "pin_reaction", ancf::NodeRef::Ground(), "pin"}};
  return f;
}

int Run(Options& o, const CLI::App& app) {
  Resolve(o);
  // Output paths before any work: a bad one is bad input, not a lost run.
  ancf::cli::CheckOutputs({{"--json", o.json_path},
                           {"--csv", o.csv_path},
                           {"--hdf5", o.hdf5_path},
                           {"--dump-model", o.dump_path},
                           {"--checkpoint", o.checkpoint.path}},
                          o.vtk_dir);
  // From here on, a failure of the machinery (memory, a solver's set-up) still writes the summary.
  ancf::cli::SetFailureSummary(o.json_path, "--json", {{"scenario", "pendulum"}});
  ancf::cli::WarnIgnoredIntegratorOptions(app, o.analysis);
  ancf::cli::WarnStepGrid(app.get_name(), o.analysis, "--dt", "--output-dt");
  const ancf::ModelFile file = ModelOf(o);
  ancf::cli::CheckHdf5Output(o.hdf5_path, "--hdf5", file);
  // A run to continue: its checkpoint must be of this model and these options.
  ancf::cli::Checkpointing checkpoints(o.checkpoint, o.checkpoint.path, "--checkpoint", file);
  const ancf::Checkpoint* resumed = checkpoints.resumed();
  if (!o.dump_path.empty()) ancf::SaveModelFile(file, o.dump_path);

  // The model: the beam along +x from the origin, pinned at its start.
  const ancf::BuiltModel built = ancf::BuildModel(file);
  const ancf::Model& model = built.model;
  const int pin = ancf::ResolveNode(model, ancf::NodeRef::Start(o.beam.name), "pin");
  const int tip = ancf::ResolveNode(model, ancf::NodeRef::End(o.beam.name), "tip");
  const ancf::Assembly assembly(model);
  const ancf::DynamicSettings& dyn = o.analysis.dynamic;

  // Energy scale m |g| d with d the distance from the pin to the centre of mass.
  const Vec3 pin_position = ancf::NodePosition(model.reference(), pin);
  const double mgd =
      model.mass() * o.gravity.norm() * (ancf::CenterOfMass(model, model.reference()) - pin_position).norm();

  // The HDF5 file first: a resumed run's file that cannot be continued is refused before the
  // CSV is cut back.
  const std::unique_ptr<ancf::cli::ProbeOutput> hdf5 =
      ancf::cli::ScenarioHdf5(file, built, assembly, o.hdf5_path, checkpoints.kept_lines());
  ancf::OutputStream csv = resumed ? ancf::OutputStream::Continue(o.csv_path, "--csv", checkpoints.kept_lines())
                                   : ancf::OutputStream(o.csv_path, "--csv");
  if (!resumed) csv.Write("t,tip_x,tip_y,tip_z,angle,kinetic,potential,elastic,total_energy,phi_max,phi_dot_max\n");
  ancf::cli::Progress progress("pendulum", o.verbosity);
  if (resumed) progress.StartAt((resumed->state.t - dyn.t0) / (dyn.t_end - dyn.t0));
  const auto start = std::chrono::steady_clock::now();
  double e0 = std::nan(""), drift = 0.0, phi_max = 0.0, phi_dot_max = 0.0;
  if (resumed) {
    const nlohmann::json& x = resumed->extra;
    e0 = x.value("e0", e0);
    drift = x.value("drift", drift);
    phi_max = x.value("phi_max", phi_max);
    phi_dot_max = x.value("phi_dot_max", phi_dot_max);
  }
  // Each sample: CSV row (flushed), energy drift, constraint violations, progress.
  std::unique_ptr<ancf::VtkSeries> vtk;
  if (!o.vtk_dir.empty()) vtk = std::make_unique<ancf::VtkSeries>(model, o.vtk_dir, "pendulum");
  if (vtk && resumed) vtk->Continue(resumed->state.sample_count);
  auto on_sample = [&](const ancf::Sample& s) {
    if (vtk) vtk->Write(s.t, s.q, s.v);
    if (hdf5) hdf5->Write({s.t, &s.q, &s.v, &s.lambda, {s.t, 1.0}, s.kinetic});
    const Vec3 tip_position = ancf::NodePosition(s.q, tip);
    if (std::isnan(e0)) e0 = s.total;
    drift = std::max(drift, std::abs(s.total - e0));
    phi_max = std::max(phi_max, s.phi_max);
    phi_dot_max = std::max(phi_dot_max, s.phi_dot_max);
    if (csv.is_open()) {
      csv.Write((ancf::CsvRow() << s.t << tip_position.x() << tip_position.y() << tip_position.z()
                                << ChordAngle(ancf::NodePosition(s.q, pin), tip_position) << s.kinetic << s.potential
                                << s.elastic << s.total << s.phi_max << s.phi_dot_max)
                    .str());
    }
    progress.Update((s.t - dyn.t0) / (dyn.t_end - dyn.t0), "t = " + ancf::FormatRounded(s.t, 4) + " s");
  };
  ancf::Analysis analysis = file.analysis;
  checkpoints.Attach(analysis.dynamic, [&]() {
    return nlohmann::json{{"e0", e0}, {"drift", drift}, {"phi_max", phi_max}, {"phi_dot_max", phi_dot_max}};
  });
  const ancf::Trajectory traj = ancf::RunAnalysis(assembly, analysis, on_sample).trajectory;
  checkpoints.Finish(traj);
  csv.Close();
  progress.Finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (o.verbosity.verbose) std::cerr << ancf::cli::StatsLine("pendulum", o.analysis.integrator, traj.stats) << "\n";
  // The last sample; a resumed run that stopped before its first new output time ends where it
  // resumed.
  struct {
    double t;
    Eigen::VectorXd q;
  } last{traj.samples.empty() ? traj.end.t : traj.samples.back().t,
         traj.samples.empty() ? traj.end.q : traj.samples.back().q};
  const Vec3 tip_final = ancf::NodePosition(last.q, tip);
  const bool ida = o.analysis.integrator == ancf::Integrator::kIda;
  const std::string name(ancf::ToString(o.analysis.integrator));

  // The summary.
  const ancf::TaperedBeamSpec& beam = o.beam;
  nlohmann::json j;
  j["scenario"] = "pendulum";
  j["input"] = ancf::cli::BeamInputJson(beam.taper, beam.formulation, beam.length, beam.section, beam.material, true);
  j["input"].update(
      {{"integrator", name},
       {"elements", beam.elements},
       {"gravity", Values(o.gravity)},
       {"t_end", dyn.t_end},
       {"output_dt", dyn.output_dt},
       {"max_steps", dyn.max_steps},
       {"max_seconds", std::isfinite(dyn.max_seconds) ? nlohmann::json(dyn.max_seconds) : nlohmann::json()}});
  const ancf::Analysis& a = o.analysis;
  if (ida) {
    j["input"]["rtol"] = a.ida.rtol;
    j["input"]["atol"] = std::isfinite(o.atol) ? nlohmann::json(o.atol) : nlohmann::json();
    j["input"]["max_order"] = a.ida.max_order;
    j["input"]["max_iterations"] = a.ida.max_iterations;
    j["input"]["min_step"] = a.ida.min_step;
  } else {
    j["input"]["dt"] = a.alpha.dt;
    j["input"]["rho_inf"] = a.alpha.rho_inf;
    j["input"]["alpha"] = a.alpha.alpha;
    j["input"]["max_iterations"] = a.alpha.max_iterations;
  }
  j["final"] = {{"t", last.t}, {"tip_position", Values(tip_final)}};
  j["energy_drift_relative"] = mgd > 0.0 ? drift / mgd : 0.0;
  j["max_constraint_violation"] = {{"position", phi_max}, {"velocity", phi_dot_max}};
  j["t_reached"] = traj.t_reached;
  ancf::cli::AddDynamicRunJson(j, a, traj, wall);
  j["message"] = traj.report.message;
  if (hdf5) hdf5->Finish(j);
  if (!o.json_path.empty()) ancf::cli::WriteJson(j, o.json_path);
  if (!ancf::cli::StdoutTaken({o.json_path, o.csv_path, o.dump_path})) {
    std::cout << "pendulum: " << name << ", " << beam.elements << " elements, taper " << ancf::ToString(beam.taper)
              << ", E = " << beam.material.E << " Pa\n";
    ancf::cli::PrintDynamicRun(std::cout, traj, wall);
    std::cout << "  energy drift " << std::setprecision(3) << j["energy_drift_relative"].get<double>()
              << " of m g d = " << mgd << " J\n"
              << "  max |Phi| " << phi_max << " m, max |Phi_q v| " << phi_dot_max << " m/s\n"
              << "  tip at t = " << last.t << " s: (" << std::setprecision(6) << tip_final.x() << ", " << tip_final.y()
              << ", " << tip_final.z() << ") m, chord angle " << ChordAngle(ancf::NodePosition(last.q, pin), tip_final)
              << " rad\n";
  }
  return traj.report.ok() ? ancf::cli::kExitSuccess : ancf::cli::kExitSolverFailure;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Tapered pendulum under gravity: IDA or generalized-alpha", "pendulum"};
  ancf::cli::Configure(app);
  Options o;
  AddOptions(app, o);
  return ancf::cli::Run(app, argc, argv, [&]() { return Run(o, app); });
}
