// The `element` executable's options and computation (see element.hpp).
#include "scenarios/element/element.hpp"

#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>

#include "engine/base/format.hpp"
#include "engine/io/vtk_writer.hpp"
#include "engine/model/model.hpp"

namespace ancf::element_cli {
namespace {

nlohmann::json Rows(const Mat24& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) rows.push_back(std::vector<double>(m.row(i).begin(), m.row(i).end()));
  return rows;
}

std::vector<double> Values(const Vec24& v) { return {v.begin(), v.end()}; }

// "INDEX=DELTA" with INDEX in 0..23 and a finite DELTA.
std::pair<int, double> ParsePerturbation(const std::string& text) {
  const std::size_t eq = text.find('=');
  const std::string bad =
      "--perturb " + text + ": expected INDEX=DELTA with INDEX in 0..23 and DELTA in m (or - for slopes)";
  if (eq == std::string::npos) throw std::invalid_argument(bad);
  int index = -1;
  double delta = 0.0;
  if (!CLI::detail::lexical_cast(text.substr(0, eq), index) || !CLI::detail::lexical_cast(text.substr(eq + 1), delta) ||
      index < 0 || index >= kElementDofs || !std::isfinite(delta)) {
    throw std::invalid_argument(bad);
  }
  return {index, delta};
}

// A result that overflows (extreme magnitudes of the inputs) is bad input, never printed:
// "stiffness[0][3] = inf (SI units) is not finite ...".
void RequireFinite(const Eigen::MatrixXd& values, const std::string& quantity, const std::string& unit) {
  for (Eigen::Index i = 0; i < values.rows(); ++i) {
    for (Eigen::Index j = 0; j < values.cols(); ++j) {
      if (std::isfinite(values(i, j))) continue;
      std::string where = quantity;
      if (values.size() > 1) where += "[" + std::to_string(i) + "]";
      if (values.cols() > 1) where += "[" + std::to_string(j) + "]";
      throw std::invalid_argument(where + " = " + FormatNumber(values(i, j)) + " " + unit +
                                  " is not finite (floating-point overflow): the magnitudes of --length, --a0, --a1, "
                                  "--b0, --b1, --E, --rho, --gravity and --perturb are out of the range of doubles");
    }
  }
}

}  // namespace

void AddOptions(CLI::App& app, Options& o) {
  cli::Configure(app);
  cli::AddTaper(app, o.taper);
  cli::AddFormulation(app, o.formulation);
  cli::AddNumber(app, "--length", o.length, "m", "element length");
  cli::AddSection(app, o.section);
  cli::AddMaterial(app, o.material, true);
  cli::AddQuadrature(app, o.quadrature);
  cli::AddVector3(app, "--gravity", o.gravity, "m/s2", "gravitational acceleration");
  app.add_option("--perturb", o.perturb,
                 "[m or -] INDEX=DELTA: add DELTA to reference coordinate INDEX (0-23); repeatable");
  app.add_option("--json", o.json_path, "output file, - for stdout (default -)")->type_name("FILE|-");
  app.add_option("--vtk", o.vtk_dir, "ParaView output folder: element_0.vtu (reference), element_1.vtu (perturbed)")
      ->type_name("DIR");
  cli::AddVerbosity(app, o.verbosity);
  app.get_option("--perturb")->type_name("INDEX=DELTA");
  app.get_option("--taper")->type_name("I|II|II-consistent");
}

Result Compute(const Options& o) {
  if (!(o.length > 0.0)) {
    throw std::invalid_argument("--length = " + FormatNumber(o.length) + " m: must be > 0");
  }
  // Reference: along x from the origin, unit gradients e_x, e_y, e_z at both nodes.
  Vec24 e0 = Vec24::Zero();
  for (int node = 0; node < 2; ++node) {
    e0(12 * node + 0) = node * o.length;
    e0(12 * node + 3) = 1.0;
    e0(12 * node + 7) = 1.0;
    e0(12 * node + 11) = 1.0;
  }
  const BeamElement element(e0, o.section, o.material, o.taper, o.quadrature, o.formulation);

  // Current coordinates: the reference plus the requested perturbations.
  Result r;
  r.e = e0;
  nlohmann::json perturbations = nlohmann::json::array();
  for (const std::string& p : o.perturb) {
    const auto [index, delta] = ParsePerturbation(p);
    r.e(index) += delta;
    perturbations.push_back({{"index", index}, {"delta", delta}});
  }

  Mat24 M, K;
  Vec24 Qg, f;
  element.CalcMass(M);
  element.CalcGravityForce(o.gravity, Qg);
  element.CalcInternalForce(r.e, f);
  element.CalcStiffness(r.e, K);
  const double energy = element.StrainEnergy(r.e);
  RequireFinite(M, "mass", "(SI units)");
  RequireFinite(Qg, "gravity_force", "(SI units)");
  RequireFinite(f, "internal_force", "(SI units)");
  RequireFinite(K, "stiffness", "(SI units)");
  RequireFinite(Eigen::MatrixXd::Constant(1, 1, energy), "energy", "J");

  r.gauss_points = element.quadrature().nx * element.quadrature().ny * element.quadrature().nz;
  r.length = element.length();
  r.mass = element.mass();
  nlohmann::json& out = r.json;
  out["input"] = cli::BeamInputJson(o.taper, o.formulation, o.length, o.section, o.material, true);
  out["input"].update({{"quadrature", {o.quadrature.nx, o.quadrature.ny, o.quadrature.nz}},
                       {"gravity", {o.gravity.x(), o.gravity.y(), o.gravity.z()}},
                       {"perturb", perturbations}});
  out["mass"] = Rows(M);
  out["gravity_force"] = Values(Qg);
  out["internal_force"] = Values(f);
  out["stiffness"] = Rows(K);
  out["energy"] = energy;
  return r;
}

int Run(const Options& o) {
  cli::CheckOutputs({{"--json", o.json_path}}, o.vtk_dir);
  const Result r = Compute(o);

  // ParaView: the element as a one-element model (same reference), then the perturbed state.
  if (!o.vtk_dir.empty()) {
    Model model;
    TaperedBeamSpec spec;
    spec.name = "element";
    spec.length = o.length;
    spec.section = o.section;
    spec.material = o.material;
    spec.taper = o.taper;
    spec.quadrature = o.quadrature;
    spec.formulation = o.formulation;
    model.AddTaperedBeam(spec);
    VtkSeries vtk(model, o.vtk_dir, "element");
    vtk.Write(0.0, model.reference(), Eigen::VectorXd());
    vtk.Write(1.0, Eigen::VectorXd(r.e), Eigen::VectorXd());
  }
  if (o.verbosity.verbose) {
    std::cerr << "element: " << r.gauss_points << " Gauss points, length " << r.length << " m, mass " << r.mass
              << " kg\n";
  }

  cli::WriteJson(r.json, o.json_path);
  if (o.json_path != "-") {
    std::cout << "element: taper " << ToString(o.taper) << ", mass " << r.mass << " kg, energy "
              << r.json["energy"].get<double>() << " J; written to " << o.json_path << "\n";
  }
  return cli::kExitSuccess;
}

}  // namespace ancf::element_cli
