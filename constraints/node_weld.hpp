// Weld of two nodes (docs/theory.md §5.2): all 12 coordinates equal,
//   Phi = q_a - q_b   (12 equations: 3 in m, 9 dimensionless), x = the lower-numbered node's 12
// coordinates, then the other's.
#pragma once

#include <memory>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

// node_a, node_b >= 0 and distinct.
std::unique_ptr<Constraint> MakeNodeWeld(int node_a, int node_b);

}  // namespace ancf
