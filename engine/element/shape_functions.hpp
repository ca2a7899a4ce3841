// Shape functions of the fully parameterized 3-D ANCF beam element on a linearly tapered
// section (docs/theory.md §2; Orzechowski & Fraczek eq. 2-6), on the parametric cube
// xi in [0, 1], eta, zeta in [-1/2, 1/2]:
//   s1 = 1 - 3xi^2 + 2xi^3, s2 = l(xi - 2xi^2 + xi^3), s5 = 3xi^2 - 2xi^3, s6 = l(-xi^2 + xi^3),
//   model I : s3 = (1-xi) a(xi) eta, s4 = (1-xi) b(xi) zeta, s7 = xi a(xi) eta, s8 = xi b(xi) zeta,
//   model II: s3 = a0 (1-xi) eta,    s4 = b0 (1-xi) zeta,    s7 = a1 xi eta,    s8 = b1 xi zeta.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "engine/base/names.hpp"
#include "engine/base/types.hpp"
#include "engine/element/material.hpp"

namespace ancf {

// The three taper variants (docs/theory.md §3.2): I (model I, exact F), II (model II as published:
// simplified slope derivatives and reference metric subtracted), II-consistent (model II shape
// functions with the exact F = J J0^-1).
enum class Taper { kI, kII, kIIConsistent };

inline constexpr std::array<Named<Taper>, 3> kTaperNames{
    {{Taper::kI, "I"}, {Taper::kII, "II"}, {Taper::kIIConsistent, "II-consistent"}}};
inline std::string_view ToString(Taper taper) { return NameOf(kTaperNames, taper); }
// Throws InvalidParameter(key) naming the value and the choices.
inline Taper ParseTaper(std::string_view name, std::string_view key = "taper") {
  return ValueNamed(kTaperNames, name, key);
}

// Values s_k and parametric derivatives ds_k/d(xi, eta, zeta) (row k) at one point.
struct ShapeAt {
  Vec8 s;
  Mat83 ds;
};

// Shape functions of the given model (kII and kIIConsistent share model II) for an element of
// length l [m] and section sides at its ends.
ShapeAt EvalShape(Taper taper, double l, const Section& section, double xi, double eta, double zeta);

// Slope derivatives of model II as published (docs/theory.md §3.2), in the element's local frame:
// row k = (ds_k/dx, ds_k/dy, ds_k/dz) with ds_k/dx = (1/l) ds_k/dxi at fixed (eta, zeta) for all
// eight, ds3/dy = 1 - xi, ds7/dy = xi, ds4/dz = 1 - xi, ds8/dz = xi, all others zero.
Mat83 PublishedModelIIGradients(double l, const Section& section, double xi, double eta, double zeta);

}  // namespace ancf
