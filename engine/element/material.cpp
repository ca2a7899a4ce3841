// Validation of sections and materials (DESIGN §1.5).
#include "engine/element/material.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/base/format.hpp"

namespace ancf {
namespace {

// Throw "name = value unit: must be requirement" unless ok and value is finite.
void Require(bool ok, const char* name, double value, const char* unit, const char* requirement) {
  if (ok && std::isfinite(value)) return;
  throw std::invalid_argument(std::string(name) + " = " + FormatNumber(value) + (unit[0] ? " " : "") + unit +
                              ": must be " + requirement);
}

}  // namespace

std::string_view ToString(Formulation formulation) {
  return formulation == Formulation::kEnhanced ? "enhanced" : "continuum";
}

Formulation ParseFormulation(std::string_view name) {
  if (name == "continuum") return Formulation::kContinuum;
  if (name == "enhanced") return Formulation::kEnhanced;
  throw std::invalid_argument("formulation = '" + std::string(name) + "': must be one of continuum, enhanced");
}

void Validate(const Section& s) {
  Require(s.a0 > 0.0, "a0", s.a0, "m", "> 0 (section side along y at the start)");
  Require(s.a1 > 0.0, "a1", s.a1, "m", "> 0 (section side along y at the end)");
  Require(s.b0 > 0.0, "b0", s.b0, "m", "> 0 (section side along z at the start)");
  Require(s.b1 > 0.0, "b1", s.b1, "m", "> 0 (section side along z at the end)");
}

void Validate(const Material& m) {
  Require(m.E > 0.0, "E", m.E, "Pa", "> 0 and finite (Young's modulus)");
  Require(m.nu >= 0.0 && m.nu < 0.5, "nu", m.nu, "", "in [0, 0.5) (Poisson's ratio)");
  Require(m.rho > 0.0, "rho", m.rho, "kg/m3", "> 0 and finite (density)");
  Require(m.damping >= 0.0, "damping", m.damping, "s", ">= 0 and finite (Kelvin-Voigt coefficient)");
}

}  // namespace ancf
