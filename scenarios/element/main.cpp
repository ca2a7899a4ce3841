// element: the matrices of one tapered ANCF beam element as JSON (mass, gravity force, internal
// force, stiffness, strain energy), for inspection and comparison with other codes. The element
// lies along x from the origin with unit gradients; --perturb moves single coordinates.
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/element/beam_element.hpp"
#include "engine/io/vtk_writer.hpp"
#include "engine/model/model.hpp"
#include "scenarios/common/cli.hpp"

namespace {

using ancf::Mat24;
using ancf::Vec24;

nlohmann::json Rows(const Mat24& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) rows.push_back(std::vector<double>(m.row(i).begin(), m.row(i).end()));
  return rows;
}

std::vector<double> Values(const Vec24& v) { return {v.begin(), v.end()}; }

// "INDEX=DELTA" with INDEX in 0..23 and a finite DELTA.
std::pair<int, double> ParsePerturbation(const std::string& text) {
  const std::size_t eq = text.find('=');
  const std::string bad = "--perturb " + text + ": expected INDEX=DELTA with INDEX in 0..23 and DELTA in m (or - for slopes)";
  if (eq == std::string::npos) throw std::invalid_argument(bad);
  int index = -1;
  double delta = 0.0;
  if (!CLI::detail::lexical_cast(text.substr(0, eq), index) || !CLI::detail::lexical_cast(text.substr(eq + 1), delta) ||
      index < 0 || index >= ancf::kElementDofs || !std::isfinite(delta)) {
    throw std::invalid_argument(bad);
  }
  return {index, delta};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Matrices of one tapered ANCF beam element, as JSON", "element"};
  ancf::cli::Configure(app);

  ancf::Taper taper = ancf::Taper::kII;
  double length = 1.0;
  ancf::Section section{0.01, 0.03, 0.01, 0.03};
  ancf::Material material;
  ancf::Quadrature quadrature;
  ancf::Vec3 gravity(0.0, -9.81, 0.0);
  std::vector<std::string> perturb;
  std::string json_path = "-";
  std::string vtk_dir;
  ancf::cli::Verbosity verbosity;

  ancf::cli::AddTaper(app, taper);
  ancf::Formulation formulation = ancf::Formulation::kContinuum;
  ancf::cli::AddFormulation(app, formulation);
  ancf::cli::AddNumber(app, "--length", length, "m", "element length");
  ancf::cli::AddSection(app, section);
  ancf::cli::AddMaterial(app, material, true);
  ancf::cli::AddQuadrature(app, quadrature);
  ancf::cli::AddVector3(app, "--gravity", gravity, "m/s2", "gravitational acceleration");
  app.add_option("--perturb", perturb, "[m or -] INDEX=DELTA: add DELTA to reference coordinate INDEX (0-23); repeatable");
  app.add_option("--json", json_path, "output file, - for stdout (default -)")->type_name("FILE|-");
  app.add_option("--vtk", vtk_dir, "ParaView output folder: element_0.vtu (reference), element_1.vtu (perturbed)")
      ->type_name("DIR");
  ancf::cli::AddVerbosity(app, verbosity);
  app.get_option("--perturb")->type_name("INDEX=DELTA");
  app.get_option("--taper")->type_name("I|II|II-consistent");

  return ancf::cli::Run(app, argc, argv, [&]() {
    if (!(length > 0.0)) {
      throw std::invalid_argument("--length = " + ancf::FormatNumber(length) + " m: must be > 0");
    }
    // Reference: along x from the origin, unit gradients e_x, e_y, e_z at both nodes.
    Vec24 e0 = Vec24::Zero();
    for (int node = 0; node < 2; ++node) {
      e0(12 * node + 0) = node * length;
      e0(12 * node + 3) = 1.0;
      e0(12 * node + 7) = 1.0;
      e0(12 * node + 11) = 1.0;
    }
    const ancf::BeamElement element(e0, section, material, taper, quadrature, formulation);

    // Current coordinates: the reference plus the requested perturbations.
    Vec24 e = e0;
    nlohmann::json perturbations = nlohmann::json::array();
    for (const std::string& p : perturb) {
      const auto [index, delta] = ParsePerturbation(p);
      e(index) += delta;
      perturbations.push_back({{"index", index}, {"delta", delta}});
    }

    Mat24 M, K;
    Vec24 Qg, f;
    element.CalcMass(M);
    element.CalcGravityForce(gravity, Qg);
    element.CalcInternalForce(e, f);
    element.CalcStiffness(e, K);

    // ParaView: the element as a one-element model (same reference), then the perturbed state.
    if (!vtk_dir.empty()) {
      ancf::Model model;
      ancf::TaperedBeamSpec spec;
      spec.name = "element";
      spec.length = length;
      spec.section = section;
      spec.material = material;
      spec.taper = taper;
      spec.quadrature = quadrature;
      spec.formulation = formulation;
      model.AddTaperedBeam(spec);
      ancf::VtkSeries vtk(model, vtk_dir, "element");
      vtk.Write(0.0, model.reference(), Eigen::VectorXd());
      vtk.Write(1.0, Eigen::VectorXd(e), Eigen::VectorXd());
    }
    if (verbosity.verbose) {
      std::cerr << "element: " << element.quadrature().nx * element.quadrature().ny * element.quadrature().nz
                << " Gauss points, length " << element.length() << " m, mass " << element.mass() << " kg\n";
    }

    nlohmann::json out;
    out["input"] = {{"taper", std::string(ancf::ToString(taper))},
                    {"formulation", std::string(ancf::ToString(formulation))},
                    {"length", length},
                    {"a0", section.a0}, {"a1", section.a1}, {"b0", section.b0}, {"b1", section.b1},
                    {"E", material.E}, {"nu", material.nu}, {"rho", material.rho},
                    {"damping", material.damping},
                    {"quadrature", {quadrature.nx, quadrature.ny, quadrature.nz}},
                    {"gravity", {gravity.x(), gravity.y(), gravity.z()}},
                    {"perturb", perturbations}};
    out["mass"] = Rows(M);
    out["gravity_force"] = Values(Qg);
    out["internal_force"] = Values(f);
    out["stiffness"] = Rows(K);
    out["energy"] = element.StrainEnergy(e);
    ancf::cli::WriteJson(out, json_path);
    if (json_path != "-") {
      std::cout << "element: taper " << ancf::ToString(taper) << ", mass " << element.mass()
                << " kg, energy " << out["energy"].get<double>() << " J; written to " << json_path << "\n";
    }
    return ancf::cli::kExitSuccess;
  });
}
