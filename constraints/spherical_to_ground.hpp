// Spherical joint (pin) of a node to a fixed ground point p (docs/theory.md §5.2):
//   Phi = r - p   (3 equations, m), x = r = q[12 n .. 12 n + 2].
#pragma once

#include <memory>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

// node >= 0; point p [m], finite.
std::unique_ptr<Constraint> MakeSphericalToGround(int node, const Vec3& point);

}  // namespace ancf
