// Section (linear taper of a rectangular cross section) and St. Venant-Kirchhoff material with
// optional Kelvin-Voigt damping (docs/theory.md §2.1, §3.3, §3.5). Validation messages name the
// parameter, its value and its unit (docs/reliability.md, section 2).
#pragma once

#include <array>
#include <string_view>

#include "engine/base/names.hpp"

namespace ancf {

// How the material law is integrated (issue #6; Nachbagauer, Gruber & Gerstmayr, J. Comput.
// Nonlinear Dyn. 8 (2013)): kContinuum integrates the isotropic St. Venant-Kirchhoff law with
// the element's full rule (the paper's element, which locks); kEnhanced splits the Voigt
// stiffness into D0 = diag(E, E, E, G, k G, k G) on the full rule (k = 10(1+nu)/(12+11nu) on the
// two shears involving the beam axis) and the Poisson coupling Dv = C_iso(normal) - E I
// integrated on the beam axis only (eta = zeta = 0, weighted by the section area).
enum class Formulation { kContinuum, kEnhanced };

inline constexpr std::array<Named<Formulation>, 2> kFormulationNames{
    {{Formulation::kContinuum, "continuum"}, {Formulation::kEnhanced, "enhanced"}}};
inline std::string_view ToString(Formulation formulation) { return NameOf(kFormulationNames, formulation); }
// Throws InvalidParameter(key) naming the value and the choices.
inline Formulation ParseFormulation(std::string_view name, std::string_view key = "formulation") {
  return ValueNamed(kFormulationNames, name, key);
}

// Rectangular cross section whose sides vary linearly between the element's two nodes:
// a along the section's y axis, b along z; a0, b0 at node A (xi = 0), a1, b1 at node B.
struct Section {
  double a0 = 0.01;  // [m]
  double a1 = 0.01;  // [m]
  double b0 = 0.01;  // [m]
  double b1 = 0.01;  // [m]

  // Side along y at xi in [0, 1] [m]; a constant side is exactly constant (no round-off of the
  // interpolation), so that the elements of a uniform beam are equal.
  double a(double xi) const { return a0 == a1 ? a0 : (1.0 - xi) * a0 + xi * a1; }
  // Side along z at xi in [0, 1] [m], likewise.
  double b(double xi) const { return b0 == b1 ? b0 : (1.0 - xi) * b0 + xi * b1; }

  bool operator==(const Section&) const = default;
};

// Isotropic St. Venant-Kirchhoff material; damping is the Kelvin-Voigt coefficient alpha in
// S_d = alpha * C : dE/dt.
struct Material {
  double E = 2.1e11;     // Young's modulus [Pa]
  double nu = 0.3;       // Poisson's ratio [-]
  double rho = 7850.0;   // density [kg/m^3]
  double damping = 0.0;  // Kelvin-Voigt coefficient alpha [s]

  // Lame constants [Pa].
  double lambda() const { return E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)); }
  double mu() const { return E / (2.0 * (1.0 + nu)); }
};

// Throw std::invalid_argument unless every side is finite and > 0.
void Validate(const Section& section);
// Throw std::invalid_argument unless E > 0, rho > 0, 0 <= nu < 0.5, damping >= 0, all finite.
void Validate(const Material& material);

}  // namespace ancf
