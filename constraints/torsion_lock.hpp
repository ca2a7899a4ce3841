// Torsion lock at a node (docs/theory.md §5.2): the section slope r_y may not turn about the beam
// axis,
//   Phi = r_y . z0,   z0 = r_z(q0) / |r_z(q0)|   (1 equation, dimensionless),
// which for a beam along x with section axes e_y, e_z is (r_y)_z = 0. x = r_y only.
#pragma once

#include <memory>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

// node >= 0; q0 [m, -, -, -] the reference nodal coordinates, finite, with r_z != 0.
std::unique_ptr<Constraint> MakeTorsionLock(int node, const NodeVector& q0);

}  // namespace ancf
