// Joints between two bodies or a body and the ground, defined as in Adams or Exudyn
// (docs/theory.md §5.3): a point and axes in global coordinates at the reference configuration.
// Each side fixes them in its local basis once (a beam node: its gradients r_x, r_y, r_z; a rigid
// body: its axes u, v, w): a marker point p = r + o_1 X_1 + o_2 X_2 + o_3 X_3 with
// o = B0^-1 (point - r0), and a direction d = d_1 X_1 + d_2 X_2 + d_3 X_3 with d = B0^-1 axis,
// B0 = [X_1 X_2 X_3] at the reference. The ground's are constant. With side i = `node`, side
// j = `to`, the axis a, and b1, b2 unit and perpendicular to a and each other (b2 = a x b1):
//   spherical    p_i - p_j = 0                                            3 rows [m]
//   revolute     spherical, a_i . b1_j = 0, a_i . b2_j = 0                 5
//   cylindrical  (p_i - p_j) . b1_j = 0, (p_i - p_j) . b2_j = 0,
//                a_i . b1_j = 0, a_i . b2_j = 0                           4
//   prismatic    cylindrical, b1_i . b2_j = 0                             5
//   universal    spherical, a_i . a2_j = 0 (a on i, a2 on j, perpendicular at the reference) 4
//   fixed        spherical, y_s . t_o = 0, z_s . t_o = 0, z_s . y_o = 0                 6
//                (s the section side: node, unless only to is a beam; o the other; y, z the
//                directions of s's reference r_y, r_z, t = y x z, y_o = z x t)
//   distance     (|p_i - p_j|^2 - l^2) / (2 l) = 0, p_i the node's own point, p_j = point  1 [m]
// Drives add one rheonomic row: a revolute's angle theta(t) [rad], the rotation of i relative to
// j about a from the reference, -sin theta (c_i . b1_j) + cos theta (c_i . b2_j) = 0 with c_i = b1
// fixed on i; a prismatic's distance s(t) [m], the displacement of i relative to j along a,
// (p_i - p_j) . a_j - s(t) = 0. On a beam node the gradients stretch and shear, so the rows
// constrain directions of the cross-section frame, not an orthonormal frame; its r_x, the
// tangent of the axis, is not the section's normal once the beam shears, so where one side is a
// beam and the other is not, the beam carries the rows' section directions (a revolute's axis,
// a fixed joint's y and z) and the other side the rest. (Rows on a beam's r_x would leave its
// section free to turn against the tangent: a weld that transmits the bending moment only
// through the shear of the first element, softer the finer the mesh.)
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "constraints/common.hpp"
#include "engine/model/bilinear_constraint.hpp"

namespace ancf {

// A side of a joint: a node with its reference coordinates, or the ground (node < 0).
struct JointSide {
  int node = -1;
  NodeVector q0 = NodeVector::Zero();
  std::string name = "ground";  // for descriptions: "beam:3", "crank", "ground"
  // A beam node: its r_x (the axis' tangent) shears away from its section (r_y, r_z), so the
  // rotation rows use its section directions where they can (see MakeJoint).
  bool beam = false;
  bool is_ground() const { return node < 0; }
};

enum class JointType { kSpherical, kRevolute, kCylindrical, kPrismatic, kUniversal, kFixed, kDistance };

struct JointSpec {
  JointType type = JointType::kSpherical;
  JointSide node, to;          // i and j; node is never the ground
  Vec3 point = Vec3::Zero();   // [m], global, at the reference
  Vec3 axis = Vec3::UnitZ();   // [-], nonzero (revolute, cylindrical, prismatic, universal)
  Vec3 axis2 = Vec3::UnitX();  // [-], nonzero, perpendicular to axis (universal)
  double length = -1.0;        // distance [m] > 0; < 0: the reference distance
  bool driven = false;         // revolute angle or prismatic distance
  TimeFunction drive;          // theta(t) [rad] or s(t) [m]
};

// The kind name used in model files ("spherical", ..., "distance").
std::string_view JointTypeName(JointType type);

// Throws InvalidParameter (keys node, to, point, axis, axis2, length, angle, distance) on: a
// ground `node`, two sides on one node, a singular local basis, a zero or non-finite axis,
// axis2 not perpendicular to axis, a drive on a kind that has none, a distance joint whose
// length is zero.
std::unique_ptr<Constraint> MakeJoint(const JointSpec& spec);

// axis / |axis|; throws InvalidParameter(key) naming owner when axis is zero or not finite.
Vec3 UnitAxis(const Vec3& axis, const char* key, std::string_view owner);
// A unit vector perpendicular to the unit n: the coordinate axis least aligned with n, with its
// n component removed (the b1 of the joint rows).
Vec3 Perpendicular(const Vec3& n);

// A point / direction given in global coordinates at the reference, fixed on a side.
NodalCombination MarkerPoint(const JointSide& side, const Vec3& point, int slot);
NodalCombination MarkerDirection(const JointSide& side, const Vec3& direction, int slot);

}  // namespace ancf
