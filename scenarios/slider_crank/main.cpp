// slider_crank: the flexible slider-crank of Simeon's DAE benchmark (the CWI/Bari test set's
// "crank") in 3-D: a rigid crank driven at phi = omega t by a revolute drive, an ANCF connecting
// rod pinned to the crank and to a rigid slider on a prismatic guide, no gravity, no damping;
// started on the x axis with the rigid mechanism's velocities. The options become a model file
// (written by --dump-model), which the engine builds and runs.

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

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

// The benchmark's data [m, kg, kg m^2]: crank length, mass and moment of inertia about its pivot
// axis; rod length and square side; slider mass.
constexpr double kCrankLength = 0.15, kCrankMass = 0.36, kCrankPivotInertia = 0.002727;
constexpr double kRodLength = 0.30, kRodSide = 0.008;
constexpr double kSliderMass = 0.075552;
// Moments of the crank and slider about their other axes [kg m^2]: not part of the planar
// benchmark (no motion excites them), small and consistent with the triangle inequality.
constexpr double kSmallInertia = 1e-5;

struct Options {
  ancf::Material material{2.0e11, 0.3, 7870.0, 0.0};
  int elements = 8;
  ancf::Formulation formulation = ancf::Formulation::kEnhanced;
  double omega = 150.0;  // [rad/s]
  ancf::Analysis analysis;
  std::string integrator = "ida";
  std::string csv_path, json_path, dump_path, vtk_dir, hdf5_path;
  ancf::cli::Verbosity verbosity;

  Options() {
    analysis.type = ancf::AnalysisType::kDynamic;
    analysis.dynamic.t_end = 0.1;
    analysis.dynamic.output_dt = 1e-4;
    analysis.ida.rtol = 1e-6;
    analysis.alpha.dt = 2e-5;
  }
};

void AddOptions(CLI::App& app, Options& o) {
  ancf::Analysis& a = o.analysis;
  app.add_option("--integrator", o.integrator, "ida, generalized-alpha, newmark or hht (default ida)")
      ->type_name("NAME");
  app.add_option("--elements", o.elements, "[-] elements of the connecting rod (default 8)")->type_name("N");
  ancf::cli::AddFormulation(app, o.formulation);
  ancf::cli::AddNumber(app, "--E", o.material.E, "Pa", "the rod's Young's modulus");
  ancf::cli::AddNumber(app, "--rho", o.material.rho, "kg/m3", "the rod's density");
  ancf::cli::AddNumber(app, "--omega", o.omega, "rad/s", "crank speed of the drive");
  ancf::cli::AddTimeOptions(app, a);
  app.add_option("--csv", o.csv_path, "CSV time series (one row per output time)")->type_name("FILE");
  ancf::cli::AddHdf5Option(app, o.hdf5_path);
  app.add_option("--json", o.json_path, "JSON summary, - for stdout")->type_name("FILE|-");
  app.add_option("--vtk", o.vtk_dir, "ParaView output folder: slider_crank_<k>.vtu per output time and a .pvd")
      ->type_name("DIR");
  app.add_option("--dump-model", o.dump_path, "also write the model and its settings as a model file")
      ->type_name("FILE");
  ancf::cli::AddMaxSeconds(app, a.dynamic.max_seconds);
  ancf::cli::AddVerbosity(app, o.verbosity);
}

// The mechanism as a model file: crank, rod and slider on the x axis at t = 0 with the rigid
// mechanism's velocities (crank omega, rod -omega/2 about its crank end, slider at rest).
ancf::ModelFile ModelOf(const Options& o) {
  ancf::ModelFile f;
  f.title = "slider_crank: rigid crank driven at omega, ANCF connecting rod, rigid slider on a prismatic guide";
  f.materials.push_back({"steel", o.material});
  const Vec3 z = Vec3::UnitZ();

  ancf::RigidBodySpec crank;
  crank.name = "crank";
  crank.mass = kCrankMass;
  const double izz = kCrankPivotInertia - kCrankMass * std::pow(0.5 * kCrankLength, 2);
  crank.inertia = Vec3(kSmallInertia, izz, izz).asDiagonal();
  crank.position = Vec3(0.5 * kCrankLength, 0.0, 0.0);
  ancf::BodyEntry crank_body = ancf::BodyEntry::Rigid(crank);
  crank_body.angular_velocity = o.omega * z;
  f.bodies.push_back(crank_body);

  ancf::TaperedBeamSpec rod;
  rod.name = "rod";
  rod.start = Vec3(kCrankLength, 0.0, 0.0);
  rod.length = kRodLength;
  rod.elements = o.elements;
  rod.section = {kRodSide, kRodSide, kRodSide, kRodSide};
  rod.formulation = o.formulation;
  ancf::BodyEntry rod_body = ancf::BodyEntry::Beam(rod, "steel");
  rod_body.velocity = Vec3(0.0, o.omega * kCrankLength, 0.0);
  rod_body.angular_velocity = -o.omega * kCrankLength / kRodLength * z;
  f.bodies.push_back(rod_body);

  ancf::RigidBodySpec slider;
  slider.name = "slider";
  slider.mass = kSliderMass;
  slider.inertia = Vec3::Constant(kSmallInertia).asDiagonal();
  slider.position = Vec3(kCrankLength + kRodLength, 0.0, 0.0);
  f.bodies.push_back(ancf::BodyEntry::Rigid(slider));

  const auto joint = [](std::string kind, std::string name, ancf::NodeRef node, ancf::NodeRef to, Vec3 point,
                        Vec3 axis) {
    ancf::JointEntry e;
    e.kind = std::move(kind);
    e.name = std::move(name);
    e.node = std::move(node);
    e.other = std::move(to);
    e.has_point = true;
    e.point = point;
    e.axis = axis;
    return e;
  };
  ancf::JointEntry drive =
      joint("revolute", "crank_pivot", ancf::NodeRef::Body("crank"), ancf::NodeRef::Ground(), Vec3::Zero(), z);
  drive.driven = true;
  const std::string w = ancf::FormatNumber(o.omega);
  drive.drive = ancf::TimeFunction::Expression(w + " * t", w, "0");
  f.joints.push_back(drive);
  f.joints.push_back(
      joint("revolute", "crank_pin", ancf::NodeRef::Start("rod"), ancf::NodeRef::Body("crank"), rod.start, z));
  f.joints.push_back(
      joint("revolute", "slider_pin", ancf::NodeRef::End("rod"), ancf::NodeRef::Body("slider"), slider.position, z));
  f.joints.push_back(joint("prismatic", "guide", ancf::NodeRef::Body("slider"), ancf::NodeRef::Ground(),
                           slider.position, Vec3::UnitX()));
  f.analysis = o.analysis;
  f.outputs.probes = {{"angle", "crank_angle", ancf::NodeRef::Ground(), "crank_pivot"},
                      {"position", "slider", ancf::NodeRef::Body("slider"), ""},
                      {"driver", "driver", ancf::NodeRef::Ground(), "crank_pivot"},
                      {"energy", "energy", ancf::NodeRef::Ground(), ""}};
  return f;
}

// The rod's centreline at its middle: its middle node, or the middle of its middle element
// (cubic Hermite at xi = 1/2: (r_A + r_B) / 2 + l_e (r_A,x - r_B,x) / 8).
Vec3 RodMiddle(const ancf::Model& model, const Eigen::VectorXd& q) {
  const ancf::Body& rod = model.bodies().front();
  const std::size_t n = rod.elements.size();
  if (n % 2 == 0) return ancf::NodePosition(q, rod.nodes[n / 2]);
  const int a = rod.nodes[n / 2], b = rod.nodes[n / 2 + 1];
  const double le = rod.spec.length / static_cast<double>(n);
  return 0.5 * (q.segment<3>(12 * a) + q.segment<3>(12 * b)) +
         le / 8.0 * (q.segment<3>(12 * a + 3) - q.segment<3>(12 * b + 3));
}

int Run(Options& o, const CLI::App& app) {
  ancf::Analysis& a = o.analysis;
  a.integrator = ancf::ParseIntegrator(o.integrator, "--integrator");
  ancf::RequireParameter(std::isfinite(o.omega) && o.omega > 0.0, "--omega", o.omega, "rad/s", "> 0");
  ancf::cli::CheckStepFitsRun(a);
  a.dynamic.started = ancf::cli::Started();  // --max-seconds counts the model build too
  a.dynamic.keep_samples = false;            // streamed to the writers as they come
  if (o.verbosity.verbose) a.dynamic.log = ancf::cli::StderrLog("slider_crank");
  ancf::Validate(a);
  ancf::cli::CheckOutputs(
      {{"--json", o.json_path}, {"--csv", o.csv_path}, {"--hdf5", o.hdf5_path}, {"--dump-model", o.dump_path}},
      o.vtk_dir);
  // From here on, a failure of the machinery (memory, a solver's set-up) still writes the summary.
  ancf::cli::SetFailureSummary(o.json_path, "--json", {{"scenario", "slider_crank"}});
  ancf::cli::WarnIgnoredIntegratorOptions(app, a);
  ancf::cli::WarnStepGrid(app.get_name(), a, "--dt", "--output-dt");
  const ancf::ModelFile file = ModelOf(o);
  ancf::cli::CheckHdf5Output(o.hdf5_path, "--hdf5", file);
  if (!o.dump_path.empty()) ancf::SaveModelFile(file, o.dump_path);

  const ancf::BuiltModel built = ancf::BuildModel(file);
  const ancf::Model& model = built.model;
  const ancf::Assembly assembly(model);
  ancf::Analysis analysis = file.analysis;
  analysis.dynamic.v0 = built.v0;
  const int crank = model.rigid_bodies()[0].node, slider = model.rigid_bodies()[1].node;
  const int rod_a = model.bodies().front().nodes.front(), rod_b = model.bodies().front().nodes.back();
  const int driver_probe = 2;

  ancf::OutputStream csv(o.csv_path, "--csv");
  csv.Write("t,crank_angle,rod_angle,slider_x,slider_v,midspan_deflection,kinetic,elastic,driver_torque,phi_max\n");
  std::unique_ptr<ancf::VtkSeries> vtk;
  if (!o.vtk_dir.empty()) vtk = std::make_unique<ancf::VtkSeries>(model, o.vtk_dir, "slider_crank");
  struct Row {
    double t, crank_angle, rod_angle, slider_x, deflection;
  } last{};
  double phi_max = 0.0, turns = 0.0, previous = 0.0;
  const auto start = std::chrono::steady_clock::now();
  ancf::cli::Progress progress("slider_crank", o.verbosity);
  const std::unique_ptr<ancf::cli::ProbeOutput> hdf5 = ancf::cli::ScenarioHdf5(file, built, assembly, o.hdf5_path);
  auto on_sample = [&](const ancf::Sample& s) {
    progress.Update((s.t - analysis.dynamic.t0) / (analysis.dynamic.t_end - analysis.dynamic.t0),
                    "t = " + ancf::FormatRounded(s.t, 4) + " s");
    if (vtk) vtk->Write(s.t, s.q, s.v);
    if (hdf5) hdf5->Write({s.t, &s.q, &s.v, &s.lambda, {s.t, 1.0}, s.kinetic});
    // The crank's angle from +x, continuous over the turns.
    const Vec3 u = s.q.segment<3>(12 * crank + 3);
    const double wrapped = std::atan2(u.y(), u.x());
    if (s.t > analysis.dynamic.t0 && wrapped - previous < -std::numbers::pi) turns += 1.0;
    if (s.t > analysis.dynamic.t0 && wrapped - previous > std::numbers::pi) turns -= 1.0;
    previous = wrapped;
    const Vec3 ra = ancf::NodePosition(s.q, rod_a), rb = ancf::NodePosition(s.q, rod_b);
    const Vec3 chord = rb - ra;
    const Vec3 n = Vec3::UnitZ().cross(chord).normalized();
    last = {s.t, wrapped + 2.0 * std::numbers::pi * turns, std::atan2(chord.y(), chord.x()), s.q(12 * slider),
            (RodMiddle(model, s.q) - 0.5 * (ra + rb)).dot(n)};
    phi_max = std::max(phi_max, s.phi_max);
    if (csv.is_open()) {
      const ancf::ProbeSnapshot snapshot{s.t, &s.q, &s.v, &s.lambda, {s.t, 1.0}, s.kinetic};
      const double torque = ancf::ProbeValues(file, {built, assembly, driver_probe}, snapshot)[0];
      csv.Write((ancf::CsvRow() << s.t << last.crank_angle << last.rod_angle << last.slider_x << s.v(12 * slider)
                                << last.deflection << s.kinetic << s.elastic << torque << s.phi_max)
                    .str());
    }
  };
  const ancf::Trajectory traj = ancf::RunAnalysis(assembly, analysis, on_sample).trajectory;
  progress.Finish();
  if (o.verbosity.verbose) std::cerr << ancf::cli::StatsLine("slider_crank", a.integrator, traj.stats) << "\n";
  csv.Close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string name(ancf::ToString(a.integrator));

  nlohmann::json j;
  j["scenario"] = "slider_crank";
  j["input"] = {
      {"integrator", name}, {"elements", o.elements},   {"formulation", std::string(ancf::ToString(o.formulation))},
      {"E", o.material.E},  {"nu", o.material.nu},      {"rho", o.material.rho},
      {"omega", o.omega},   {"t_end", a.dynamic.t_end}, {"output_dt", a.dynamic.output_dt}};
  ancf::cli::AddDynamicRunJson(j, a, traj, wall);
  j["final"] = {{"t", last.t},
                {"crank_angle", last.crank_angle},
                {"rod_angle", last.rod_angle},
                {"slider_x", last.slider_x},
                {"midspan_deflection", last.deflection}};
  j["max_constraint_violation"] = phi_max;
  j["redundant_removed"] = built.redundant.size();
  if (hdf5) hdf5->Finish(j);
  if (!o.json_path.empty()) ancf::cli::WriteJson(j, o.json_path);
  if (!ancf::cli::StdoutTaken({o.json_path, o.csv_path, o.dump_path}) && !o.verbosity.quiet) {
    std::cout << "slider_crank: " << name << ", " << o.elements << " " << ancf::ToString(o.formulation)
              << " elements, E = " << o.material.E << " Pa, omega = " << o.omega << " rad/s\n";
    ancf::cli::PrintDynamicRun(std::cout, traj, wall);
    std::cout << "  at t = " << last.t << " s: crank " << std::setprecision(6) << last.crank_angle << " rad, rod "
              << last.rod_angle << " rad, slider x " << last.slider_x << " m, midspan deflection " << last.deflection
              << " m\n"
              << "  max |Phi| " << std::setprecision(3) << phi_max << ", redundant equations removed "
              << built.redundant.size() << "\n";
  }
  return traj.report.ok() ? ancf::cli::kExitSuccess : ancf::cli::kExitSolverFailure;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Flexible slider-crank: driven rigid crank, ANCF rod, rigid slider", "slider_crank"};
  ancf::cli::Configure(app);
  Options o;
  AddOptions(app, o);
  return ancf::cli::Run(app, argc, argv, [&]() { return Run(o, app); });
}
