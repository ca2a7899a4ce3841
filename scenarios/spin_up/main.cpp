// spin_up: the spin-up of a flexible beam (Kane, Ryan and Banerjee 1987; Simo and Vu-Quoc 1986):
// a beam of L = 10 m fixed to a rigid hub on the rotation axis, the hub turned about z by a
// revolute drive through the prescribed angle
//   theta(t) = (w_s / T_s) [t^2 / 2 + (T_s / 2 pi)^2 (cos(2 pi t / T_s) - 1)]   for t <= T_s,
//   theta(t) = w_s (t - T_s / 2)                                               after,
// no gravity. Above the first bending frequency (3.8 rad/s) linear floating-frame models lose
// the geometric (centrifugal) stiffening and their tip diverges; the absolute coordinates keep
// it. The options become a model file (written by --dump-model), which the engine builds and
// runs; the tip is reported in the hub's rotating frame.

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
#include "engine/io/model_kinds.hpp"
#include "engine/io/vtk_writer.hpp"
#include "engine/model/kinematics.hpp"
#include "scenarios/common/cli.hpp"
#include "scenarios/common/runner.hpp"

namespace {

using ancf::Vec3;

constexpr double kLength = 10.0;  // [m]
// The hub: a rigid body on the axis; driven, so its mass and inertia enter only the driver's
// torque [kg, kg m^2].
constexpr double kHubMass = 1.0, kHubInertia = 0.1;

struct Options {
  ancf::Material material{7e10, 0.0, 3000.0, 0.0};
  ancf::Section section{0.07746, 0.07746, 0.005164, 0.005164};  // a: in the plane of rotation
  int elements = 10;
  ancf::Formulation formulation = ancf::Formulation::kEnhanced;
  double omega = 4.0;       // [rad/s] final spin rate w_s
  double spin_time = 15.0;  // [s] T_s
  ancf::Analysis analysis;
  std::string integrator = "hht";
  std::string csv_path, json_path, dump_path, vtk_dir, hdf5_path;
  ancf::cli::Verbosity verbosity;

  Options() {
    analysis.type = ancf::AnalysisType::kDynamic;
    analysis.dynamic.t_end = 30.0;
    analysis.dynamic.output_dt = 0.05;
    analysis.ida.rtol = 1e-6;
    analysis.alpha.dt = 2e-3;
  }
};

void AddOptions(CLI::App& app, Options& o) {
  ancf::Analysis& a = o.analysis;
  app.add_option("--integrator", o.integrator, "ida, generalized-alpha, newmark or hht (default hht)")
      ->type_name("NAME");
  app.add_option("--elements", o.elements, "[-] elements of the beam (default 10)")->type_name("N");
  ancf::cli::AddFormulation(app, o.formulation)->description("continuum or enhanced (default enhanced)");
  ancf::cli::AddNumber(app, "--omega", o.omega, "rad/s", "final spin rate w_s");
  ancf::cli::AddNumber(app, "--spin-time", o.spin_time, "s", "duration T_s of the spin-up");
  ancf::cli::AddTimeOptions(app, a);
  ancf::cli::AddSection(app, o.section);
  ancf::cli::AddNumber(app, "--E", o.material.E, "Pa", "Young's modulus");
  ancf::cli::AddNumber(app, "--rho", o.material.rho, "kg/m3", "density");
  app.add_option("--csv", o.csv_path, "CSV time series (one row per output time)")->type_name("FILE");
  ancf::cli::AddHdf5Option(app, o.hdf5_path);
  app.add_option("--json", o.json_path, "JSON summary, - for stdout")->type_name("FILE|-");
  app.add_option("--vtk", o.vtk_dir, "ParaView output folder: spin_up_<k>.vtu per output time and a .pvd")
      ->type_name("DIR");
  app.add_option("--dump-model", o.dump_path, "also write the model and its settings as a model file")
      ->type_name("FILE");
  ancf::cli::AddMaxSeconds(app, a.dynamic.max_seconds);
  ancf::cli::AddVerbosity(app, o.verbosity);
}

// The prescribed hub angle and its two derivatives as expressions of t.
ancf::TimeFunction SpinUp(double omega, double spin_time) {
  const std::string w = ancf::FormatNumber(omega), T = ancf::FormatNumber(spin_time);
  const std::string k = ancf::FormatNumber(2.0 * std::numbers::pi / spin_time);  // 2 pi / T_s
  const std::string c = ancf::FormatNumber(std::pow(spin_time / (2.0 * std::numbers::pi), 2));
  const std::string before = "t <= " + T + " ? ";
  return ancf::TimeFunction::Expression(
      before + w + " / " + T + " * (t^2 / 2 + " + c + " * (cos(" + k + " * t) - 1)) : " + w + " * (t - " + T + " / 2)",
      before + w + " / " + T + " * (t - sin(" + k + " * t) / " + k + ") : " + w,
      before + w + " / " + T + " * (1 - cos(" + k + " * t)) : 0");
}

// The hub and the beam as a model file: the beam along x from the hub's centre, fixed to it.
ancf::ModelFile ModelOf(const Options& o) {
  ancf::ModelFile f;
  f.title = "spin_up: a flexible beam fixed to a rigid hub spun up to " + ancf::FormatNumber(o.omega) + " rad/s in " +
            ancf::FormatNumber(o.spin_time) + " s";
  f.materials.push_back({"material", o.material});
  ancf::RigidBodySpec hub;
  hub.name = "hub";
  hub.mass = kHubMass;
  hub.inertia = Vec3::Constant(kHubInertia).asDiagonal();
  f.bodies.push_back(ancf::BodyEntry::Rigid(hub));
  ancf::TaperedBeamSpec beam;
  beam.name = "beam";
  beam.length = kLength;
  beam.elements = o.elements;
  beam.section = o.section;
  beam.formulation = o.formulation;
  f.bodies.push_back(ancf::BodyEntry::Beam(beam, "material"));

  ancf::JointEntry drive;
  drive.kind = "revolute";
  drive.name = "drive";
  drive.node = ancf::NodeRef::Body("hub");
  drive.other = ancf::NodeRef::Ground();
  drive.has_point = true;
  drive.point = Vec3::Zero();
  drive.axis = Vec3::UnitZ();
  drive.driven = true;
  drive.drive = SpinUp(o.omega, o.spin_time);
  f.joints.push_back(drive);
  ancf::JointEntry weld;
  weld.kind = "fixed";
  weld.name = "root";
  weld.node = ancf::NodeRef::Start("beam");
  weld.other = ancf::NodeRef::Body("hub");
  f.joints.push_back(weld);
  f.analysis = o.analysis;
  f.outputs.probes = {{"angle", "hub_angle", ancf::NodeRef::Ground(), "drive"},
                      {"position", "tip", ancf::NodeRef::End("beam"), ""},
                      {"driver", "driver", ancf::NodeRef::Ground(), "drive"},
                      {"energy", "energy", ancf::NodeRef::Ground(), ""}};
  return f;
}

int Run(Options& o, const CLI::App& app) {
  ancf::Analysis& a = o.analysis;
  a.integrator = ancf::ParseIntegrator(o.integrator, "--integrator");
  ancf::RequireParameter(std::isfinite(o.omega), "--omega", o.omega, "rad/s", "finite");
  ancf::RequireParameter(std::isfinite(o.spin_time) && o.spin_time > 0.0, "--spin-time", o.spin_time, "s", "> 0");
  ancf::cli::CheckStepFitsRun(a);
  a.dynamic.started = ancf::cli::Started();  // --max-seconds counts the model build too
  a.dynamic.keep_samples = false;            // streamed to the writers as they come
  if (o.verbosity.verbose) a.dynamic.log = ancf::cli::StderrLog("spin_up");
  ancf::Validate(a);
  ancf::cli::CheckOutputs(
      {{"--json", o.json_path}, {"--csv", o.csv_path}, {"--hdf5", o.hdf5_path}, {"--dump-model", o.dump_path}},
      o.vtk_dir);
  // From here on, a failure of the machinery (memory, a solver's set-up) still writes the summary.
  ancf::cli::SetFailureSummary(o.json_path, "--json", {{"scenario", "spin_up"}});
  ancf::cli::WarnIgnoredIntegratorOptions(app, a);
  ancf::cli::WarnStepGrid(app.get_name(), a, "--dt", "--output-dt");
  const ancf::ModelFile file = ModelOf(o);
  ancf::cli::CheckHdf5Output(o.hdf5_path, "--hdf5", file);
  if (!o.dump_path.empty()) ancf::SaveModelFile(file, o.dump_path);

  const ancf::BuiltModel built = ancf::BuildModel(file);
  const ancf::Model& model = built.model;
  const ancf::Assembly assembly(model);
  const int hub = model.rigid_bodies()[0].node;
  const int tip = model.bodies().front().nodes.back();
  const std::size_t driver_probe = 2;

  ancf::OutputStream csv(o.csv_path, "--csv");
  csv.Write("t,hub_angle,tip_axial,tip_transverse,kinetic,elastic,driver_torque\n");
  std::unique_ptr<ancf::VtkSeries> vtk;
  if (!o.vtk_dir.empty()) vtk = std::make_unique<ancf::VtkSeries>(model, o.vtk_dir, "spin_up");
  struct Row {
    double t = 0.0, hub_angle = 0.0, axial = 0.0, transverse = 0.0;
  } last;
  double max_transverse = 0.0;
  const ancf::TimeFunction& drive = file.joints.front().drive;
  const auto start = std::chrono::steady_clock::now();
  ancf::cli::Progress progress("spin_up", o.verbosity);
  const std::unique_ptr<ancf::cli::ProbeOutput> hdf5 = ancf::cli::ScenarioHdf5(file, built, assembly, o.hdf5_path);
  auto on_sample = [&](const ancf::Sample& s) {
    progress.Update((s.t - file.analysis.dynamic.t0) / (file.analysis.dynamic.t_end - file.analysis.dynamic.t0),
                    "t = " + ancf::FormatRounded(s.t, 4) + " s");
    if (vtk) vtk->Write(s.t, s.q, s.v);
    if (hdf5) hdf5->Write({s.t, &s.q, &s.v, &s.lambda, {s.t, 1.0}, s.kinetic});
    // The hub's frame (its gradients u = x axis, v = y axis) and its angle from +x, taken over
    // the turns as the prescribed angle's (whatever the output interval); the tip's
    // displacement in that frame.
    const Vec3 u = s.q.segment<3>(12 * hub + 3), v = s.q.segment<3>(12 * hub + 6);
    const double prescribed = drive.Value(s.t);
    const double angle = prescribed + std::remainder(std::atan2(u.y(), u.x()) - prescribed, 2.0 * std::numbers::pi);
    const Vec3 r = ancf::NodePosition(s.q, tip) - ancf::NodePosition(s.q, hub);
    last = {s.t, angle, r.dot(u) - kLength, r.dot(v)};
    max_transverse = std::max(max_transverse, std::abs(last.transverse));
    if (csv.is_open()) {
      const ancf::ProbeSnapshot snapshot{s.t, &s.q, &s.v, &s.lambda, {s.t, 1.0}, s.kinetic};
      const double torque = ancf::ProbeValues(file, {built, assembly, driver_probe}, snapshot)[0];
      csv.Write(
          (ancf::CsvRow() << s.t << last.hub_angle << last.axial << last.transverse << s.kinetic << s.elastic << torque)
              .str());
    }
  };
  ancf::Analysis analysis = file.analysis;
  analysis.dynamic.v0 = built.v0;
  const ancf::Trajectory traj = ancf::RunAnalysis(assembly, analysis, on_sample).trajectory;
  progress.Finish();
  if (o.verbosity.verbose) std::cerr << ancf::cli::StatsLine("spin_up", a.integrator, traj.stats) << "\n";
  csv.Close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string name(ancf::ToString(a.integrator));

  nlohmann::json j;
  j["scenario"] = "spin_up";
  j["input"] = {{"integrator", name},
                {"elements", o.elements},
                {"formulation", std::string(ancf::ToString(o.formulation))},
                {"length", kLength},
                {"a0", o.section.a0},
                {"a1", o.section.a1},
                {"b0", o.section.b0},
                {"b1", o.section.b1},
                {"E", o.material.E},
                {"rho", o.material.rho},
                {"omega", o.omega},
                {"spin_time", o.spin_time},
                {"t_end", a.dynamic.t_end},
                {"output_dt", a.dynamic.output_dt}};
  ancf::cli::AddDynamicRunJson(j, a, traj, wall);
  j["final"] = {
      {"t", last.t}, {"hub_angle", last.hub_angle}, {"tip_axial", last.axial}, {"tip_transverse", last.transverse}};
  j["max_abs_tip_transverse"] = max_transverse;
  if (hdf5) hdf5->Finish(j);
  if (!o.json_path.empty()) ancf::cli::WriteJson(j, o.json_path);
  if (!ancf::cli::StdoutTaken({o.json_path, o.csv_path, o.dump_path}) && !o.verbosity.quiet) {
    std::cout << "spin_up: " << name << ", " << o.elements << " " << ancf::ToString(o.formulation)
              << " elements, spun up to " << o.omega << " rad/s in " << o.spin_time << " s\n";
    ancf::cli::PrintDynamicRun(std::cout, traj, wall);
    std::cout << "  at t = " << last.t << " s: hub angle " << std::setprecision(6) << last.hub_angle
              << " rad, tip axial " << last.axial << " m, transverse " << last.transverse << " m (max |transverse| "
              << max_transverse << " m)\n";
  }
  return traj.report.ok() ? ancf::cli::kExitSuccess : ancf::cli::kExitSolverFailure;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Spin-up of a flexible beam on a driven rigid hub", "spin_up"};
  ancf::cli::Configure(app);
  Options o;
  AddOptions(app, o);
  return ancf::cli::Run(app, argc, argv, [&]() { return Run(o, app); });
}
