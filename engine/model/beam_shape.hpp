// The reference shape of a beam's axis and its discretization into nodes (docs/theory.md,
// section 2.3): a straight line, a circular arc, or a space curve through given points. Each node
// gets its position and a section frame (tangent, y, z) that follows the curve without twist;
// each element its parametric length, the arc length of its piece of the curve.
#pragma once

#include <vector>

#include "engine/base/types.hpp"
#include "engine/element/material.hpp"

namespace ancf {

// A line (from start along axis, length), a circular arc that starts at start with its tangent
// along axis and bends about normal (right-handed: the tangent turns towards normal x axis)
// with the radius, through the angle (its length radius x angle; an arc of 2 pi is a closed
// ring whose last node is its first), or a curve through positions (one per node): cubic
// Hermite pieces with the given unit tangents (default: a C1 cubic spline, each node's tangent
// that of the parabola through it and its neighbours, parametrized by chord length) and the
// given section y axes (default: a rotation-minimizing frame from the body's y_axis at the
// first node).
struct BeamShape {
  enum class Kind { kLine, kArc, kNodes };
  Kind kind = Kind::kLine;
  double radius = 0.0;          // arc [m] > 0
  double angle = 0.0;           // arc [rad] in (0, 2 pi]
  Vec3 normal = Vec3::UnitZ();  // arc [-], perpendicular to axis
  std::vector<Vec3> positions;  // nodes [m], at least 2, consecutive ones distinct
  std::vector<Vec3> tangents;   // nodes [-], empty or one per position, nonzero
  std::vector<Vec3> y_axes;     // nodes [-], empty or one per position, not along the tangent
};

// A shape's nodes. frames[i] holds the unit tangent, y and z of node i as columns; lengths[e]
// is element e's parametric (arc) length, arc[i] the arc length from the start to node i.
struct ShapeNodes {
  std::vector<Vec3> positions;
  std::vector<Mat3> frames;
  std::vector<double> lengths;  // [m]
  std::vector<double> arc;      // [m], arc[0] = 0, arc.back() the body's length
  bool closed = false;          // the last element ends at node 0 (a ring)
};

// An arc of angle 2 pi closes (within this, relative) [-].
inline constexpr double kClosedArcTolerance = 1e-12;

// The nodes of elements pieces of shape starting at start with the unit tangent axis and the
// unit section direction y (perpendicular to axis); a line's length is length. For kNodes,
// start, axis and length are ignored (the first position and tangent, the curve's length) and
// y is made perpendicular to the first tangent. Throws InvalidParameter (keys shape.positions[i],
// shape.tangents[i], shape.y_axes[i], shape.radius, shape) on coincident consecutive points,
// tangents that reverse, section axes along the tangent, or a curvature radius below half the
// section's larger side (naming the element), section giving the sides along the length.
ShapeNodes DiscretizeShape(const BeamShape& shape, const Vec3& start, const Vec3& axis, const Vec3& y, double length,
                           int elements, const Section& section);

}  // namespace ancf
