// element: the matrices of one tapered ANCF beam element as JSON (mass, gravity force, internal
// force, stiffness, strain energy), for inspection and comparison with other codes. The element
// lies along x from the origin with unit gradients; --perturb moves single coordinates. The
// options and the computation are in element.hpp (shared with the option fuzzer).
#include <iostream>
#include <string>

#include "engine/io/vtk_writer.hpp"
#include "engine/model/model.hpp"
#include "scenarios/common/cli.hpp"
#include "scenarios/element/element.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Matrices of one tapered ANCF beam element, as JSON", "element"};
  ancf::element_cli::Options o;
  ancf::element_cli::AddOptions(app, o);

  return ancf::cli::Run(app, argc, argv, [&]() {
    const ancf::element_cli::Result r = ancf::element_cli::Compute(o);

    // ParaView: the element as a one-element model (same reference), then the perturbed state.
    if (!o.vtk_dir.empty()) {
      ancf::Model model;
      ancf::TaperedBeamSpec spec;
      spec.name = "element";
      spec.length = o.length;
      spec.section = o.section;
      spec.material = o.material;
      spec.taper = o.taper;
      spec.quadrature = o.quadrature;
      spec.formulation = o.formulation;
      model.AddTaperedBeam(spec);
      ancf::VtkSeries vtk(model, o.vtk_dir, "element");
      vtk.Write(0.0, model.reference(), Eigen::VectorXd());
      vtk.Write(1.0, Eigen::VectorXd(r.e), Eigen::VectorXd());
    }
    if (o.verbosity.verbose) {
      std::cerr << "element: " << r.gauss_points << " Gauss points, length " << r.length << " m, mass " << r.mass
                << " kg\n";
    }

    ancf::cli::WriteJson(r.json, o.json_path);
    if (o.json_path != "-") {
      std::cout << "element: taper " << ancf::ToString(o.taper) << ", mass " << r.mass << " kg, energy "
                << r.json["energy"].get<double>() << " J; written to " << o.json_path << "\n";
    }
    return ancf::cli::kExitSuccess;
  });
}
