// Reference scales of a model (docs/theory.md §6.5), one definition for every solver: the units
// in which its tolerances and scalings are relative.
//   length L [m]            the longest beam, or twice the largest rigid body's length
//   velocity V [m/s]        sqrt(|g| L) under the net gravity g = sum of the gravity loads,
//                           else L / (1 s)
//   force F [N]             the larger of the weight m |g| and the largest component of the
//                           external load vector Q_ext(q0) at the given instant, else 1 N
//   axial_stiffness EA [N]  the largest E A of the elements (the round-off floor of the
//                           internal forces is a few eps EA)
// Statics scales its residual and multipliers by max(F, 1e-4 EA X_ref / L) (X_ref = max(L, the
// largest position coordinate); engine/statics/statics.cpp); generalized-alpha and IDA
// take their absolute tolerances as rtol L (positions), rtol V (velocities), rtol F
// (multipliers).
#pragma once

#include "engine/assembly/assembly.hpp"

namespace ancf {

struct ReferenceScales {
  double length = 1.0;           // [m]
  double velocity = 1.0;         // [m/s]
  double force = 1.0;            // [N]
  double load = 0.0;             // [N] the weight or largest load component itself, 0 when none
  double axial_stiffness = 0.0;  // [N]
};

// The scales of assembly's model, with the external loads evaluated at loads (time and load
// factor) in the reference configuration; the weight uses the gravity loads at full value.
ReferenceScales Scales(const Assembly& assembly, const Instant& loads = {});

}  // namespace ancf
