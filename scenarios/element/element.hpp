// The `element` executable's options and computation, shared by its main() and by the option
// fuzzer (fuzz/element_cli_fuzzer.cpp), so that both parse exactly the same command line.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "engine/element/beam_element.hpp"
#include "scenarios/common/cli.hpp"

namespace ancf::element_cli {

// Every option of `element` with its default (docs/scenarios.md, section 5).
struct Options {
  Taper taper = Taper::kII;
  Formulation formulation = Formulation::kContinuum;
  double length = 1.0;                      // [m]
  Section section{0.01, 0.03, 0.01, 0.03};  // [m]
  Material material;
  Quadrature quadrature;
  Vec3 gravity = Vec3(0.0, -9.81, 0.0);  // [m/s^2]
  std::vector<std::string> perturb;      // "INDEX=DELTA" each
  std::string json_path = "-";
  std::string vtk_dir;
  cli::Verbosity verbosity;
};

// Configure app (cli::Configure) and add every option of `element`, bound to options.
void AddOptions(CLI::App& app, Options& options);

// What one run computes: the JSON document and what the ParaView output and --verbose need.
struct Result {
  nlohmann::json json;  // input, mass, gravity_force, internal_force, stiffness, energy
  Vec24 e;              // current coordinates: the reference plus the perturbations
  int gauss_points = 0;
  double length = 0.0;  // [m]
  double mass = 0.0;    // [kg]
};

// Check the options, build the element, apply the perturbations and compute its matrices.
// Throws std::invalid_argument naming the option, value and unit on bad input.
Result Compute(const Options& options);

// The executable's work: Compute, the ParaView frames (the reference and the perturbed state)
// and the JSON; returns the exit code.
int Run(const Options& options);

}  // namespace ancf::element_cli
