// Prescribed motion of one nodal coordinate (docs/theory.md §5.2, rheonomic): coordinate c of a
// node follows q(t) = q0 + s A f(t), so with x = q[12 n + c]
//   Phi = x - q0 - s A f(t),   Phi_t = -s A f'(t),   gamma = -Phi_tt = s A f''(t),
// where s = Instant::scale is the static load factor (1 in dynamics). Units of x, q0 and A: m for
// position components (c = 0..2), dimensionless for gradients (c = 3..11).
#pragma once

#include <memory>

#include "engine/model/constraint.hpp"
#include "engine/model/time_function.hpp"

namespace ancf {

// node >= 0; component c in 0..11 ([r, r_x, r_y, r_z] order); q0 and amplitude A [m or -],
// finite; f a valid time function.
std::unique_ptr<Constraint> MakePrescribedMotion(int node, int component, double q0, double amplitude, TimeFunction f);

}  // namespace ancf
