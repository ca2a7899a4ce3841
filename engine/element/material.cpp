// Validation of sections and materials: InvalidParameter with the model file's keys.
#include "engine/element/material.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/base/errors.hpp"

namespace ancf {

void Validate(const Section& s) {
  RequireParameter(s.a0 > 0.0, "a0", s.a0, "m", "> 0 (section side along y at the start)");
  RequireParameter(s.a1 > 0.0, "a1", s.a1, "m", "> 0 (section side along y at the end)");
  RequireParameter(s.b0 > 0.0, "b0", s.b0, "m", "> 0 (section side along z at the start)");
  RequireParameter(s.b1 > 0.0, "b1", s.b1, "m", "> 0 (section side along z at the end)");
}

void Validate(const Material& m) {
  RequireParameter(m.E > 0.0, "E", m.E, "Pa", "> 0 and finite (Young's modulus)");
  RequireParameter(m.nu >= 0.0 && m.nu < 0.5, "nu", m.nu, "", "in [0, 0.5) (Poisson's ratio)");
  RequireParameter(m.rho > 0.0, "rho", m.rho, "kg/m3", "> 0 and finite (density)");
  RequireParameter(m.damping >= 0.0, "damping", m.damping, "s", ">= 0 and finite (Kelvin-Voigt coefficient)");
}

}  // namespace ancf
