// Clamp: all 12 coordinates of a node fixed at their reference values (docs/theory.md §5.2),
//   Phi = x - q0   (12 equations: 3 in m, 9 dimensionless), x = q[12 n .. 12 n + 11].
#pragma once

#include <memory>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

// node >= 0; q0 [m, -, -, -] the fixed nodal coordinates, finite.
std::unique_ptr<Constraint> MakeClamp(int node, const NodeVector& q0);

}  // namespace ancf
