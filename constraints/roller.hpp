// Roller: chosen position components of a node fixed at those of a point p (docs/theory.md §5.2),
//   Phi_i = r_c - p_c   for each fixed component c (ascending), 1 to 3 equations, m;
// x = the fixed components of r. The node slides freely along the directions that are not fixed.
#pragma once

#include <array>
#include <memory>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

// node >= 0; fixed[c] fixes component c (x, y, z) of r, at least one; point p [m], finite.
std::unique_ptr<Constraint> MakeRoller(int node, std::array<bool, 3> fixed, const Vec3& point);

}  // namespace ancf
