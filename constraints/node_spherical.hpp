// Node-to-node spherical joint (docs/theory.md §5.2): two nodes share their position,
//   Phi = r_a - r_b   (3 equations, m), x = positions of the lower-numbered node, then the other.
#pragma once

#include <memory>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

// node_a, node_b >= 0 and distinct.
std::unique_ptr<Constraint> MakeNodeSpherical(int node_a, int node_b);

}  // namespace ancf
