// Revolute joint of a node to ground about a fixed axis n through a point p (docs/theory.md §5.2).
// The position is fixed and the nodal gradient r_k (k one of x, y, z) that is parallel to n in the
// reference q0 stays parallel to n: its components along two unit vectors t1, t2 with
// (t1, t2, n) orthonormal vanish,
//   Phi = [r - p (3, m);  t1 . r_k (-);  t2 . r_k (-)]   (5 equations), x = [r, r_k].
// The node frame may then only turn about n (and r_k may stretch along n).
#pragma once

#include <memory>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

// Relative tolerance on |r_k x n| <= kRevoluteParallelTolerance |r_k| that selects the gradient
// r_k of q0 parallel to the axis [-].
inline constexpr double kRevoluteParallelTolerance = 1e-9;

// node >= 0; q0 [m, -, -, -] the reference nodal coordinates, finite; point p [m], finite;
// axis n [-] nonzero and finite (normalized here), parallel to one gradient of q0.
std::unique_ptr<Constraint> MakeRevoluteToGround(int node, const NodeVector& q0, const Vec3& point, const Vec3& axis);

}  // namespace ancf
