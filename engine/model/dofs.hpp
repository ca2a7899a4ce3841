// Global numbering of the generalized coordinates: node n owns q[12 n .. 12 n + 11] in the
// order [r, r_x, r_y, r_z] (docs/theory.md §1.2).
#pragma once

#include "engine/base/types.hpp"

namespace ancf {

// Offsets of the four nodal vectors inside a node's 12 coordinates.
inline constexpr int kPosition = 0;
inline constexpr int kSlopeX = 3;
inline constexpr int kSlopeY = 6;
inline constexpr int kSlopeZ = 9;

// Index into q of component c (0..11) of node n.
inline constexpr int NodeDof(int node, int component) { return kNodeDofs * node + component; }

// Whether global coordinate dof is a gradient (dimensionless) rather than a position (m).
inline constexpr bool IsSlope(int dof) { return dof % kNodeDofs >= kSlopeX; }

}  // namespace ancf
