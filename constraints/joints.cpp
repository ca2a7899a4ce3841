// Joints between bodies and to the ground (see joints.hpp).
#include "constraints/joints.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "engine/base/errors.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

// An axis runs along a beam's tangent when |cos| of their angle reaches this (60 degrees) [-].
constexpr double kAlongTangentCosine = 0.5;

// Largest |a . a2| of unit axes that counts as perpendicular [-]: the universal joint's row
// a . a2 = 0 must hold at the reference.
constexpr double kPerpendicularTolerance = 1e-9;
// Smallest |det B0| of a side's reference basis relative to the product of its column lengths.
constexpr double kBasisTolerance = 1e-12;

Mat3 Basis(const JointSide& side) {
  Mat3 B;
  B << side.q0.segment<3>(kSlopeX), side.q0.segment<3>(kSlopeY), side.q0.segment<3>(kSlopeZ);
  return B;
}

// B0^-1 y; throws (key: the side's, node or to) when B0 is singular.
Vec3 Local(const JointSide& side, const Vec3& y, const char* key) {
  const Mat3 B = Basis(side);
  const double lengths = B.col(0).norm() * B.col(1).norm() * B.col(2).norm();
  if (!(std::abs(B.determinant()) > kBasisTolerance * lengths)) {
    throw InvalidParameter(key, "joint side " + side.name +
                                    ": its reference axes are singular (det = " + FormatNumber(B.determinant()) + ")");
  }
  return B.partialPivLu().solve(y);
}

// s_a y_a + s_b y_b.
NodalCombination Combine(const NodalCombination& y_a, double s_a, const NodalCombination& y_b, double s_b) {
  NodalCombination y;
  for (std::size_t k = 0; k < y.alpha.size(); ++k) y.alpha[k] = s_a * y_a.alpha[k] + s_b * y_b.alpha[k];
  y.constant = s_a * y_a.constant + s_b * y_b.constant;
  return y;
}

NodalCombination Constant(const Vec3& c) {
  NodalCombination y;
  y.constant = c;
  return y;
}

BilinearRow Dot(const NodalCombination& a, const NodalCombination& b, double weight = 1.0) {
  BilinearRow row;
  row.terms.push_back({weight, a, b});
  return row;
}

}  // namespace

std::string_view JointTypeName(JointType type) {
  switch (type) {
    case JointType::kSpherical: return "spherical";
    case JointType::kRevolute: return "revolute";
    case JointType::kCylindrical: return "cylindrical";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kUniversal: return "universal";
    case JointType::kFixed: return "fixed";
    case JointType::kDistance: return "distance";
  }
  return "joint";
}

Vec3 UnitAxis(const Vec3& axis, const char* key, std::string_view owner) {
  if (!axis.allFinite() || axis.norm() == 0.0) {
    throw InvalidParameter(key, std::string(owner) + " " + key + " = " + FormatVector(axis) +
                                    " (dimensionless): must be a nonzero finite vector");
  }
  return axis.normalized();
}

Vec3 Perpendicular(const Vec3& n) {
  Eigen::Index least = 0;
  n.cwiseAbs().minCoeff(&least);
  const Vec3 e = Vec3::Unit(least);
  return (e - e.dot(n) * n).normalized();
}

NodalCombination MarkerPoint(const JointSide& side, const Vec3& point, int slot) {
  if (side.is_ground()) return Constant(point);
  const Vec3 o = Local(side, point - side.q0.head<3>(), slot == 0 ? "node" : "to");
  NodalCombination y;
  const auto base = static_cast<std::size_t>(4 * slot);
  y.alpha[base] = 1.0;
  for (std::size_t k = 0; k < 3; ++k) y.alpha[base + 1 + k] = o(static_cast<Eigen::Index>(k));
  return y;
}

NodalCombination MarkerDirection(const JointSide& side, const Vec3& direction, int slot) {
  if (side.is_ground()) return Constant(direction);
  const Vec3 d = Local(side, direction, slot == 0 ? "node" : "to");
  NodalCombination y;
  const auto base = static_cast<std::size_t>(4 * slot);
  for (std::size_t k = 0; k < 3; ++k) y.alpha[base + 1 + k] = d(static_cast<Eigen::Index>(k));
  return y;
}

std::unique_ptr<Constraint> MakeJoint(const JointSpec& spec) {
  const std::string kind(JointTypeName(spec.type));
  const std::string owner = kind + " joint";
  if (spec.node.is_ground()) {
    throw InvalidParameter("node", owner + " node = ground: the first side must be a body");
  }
  if (spec.node.node == spec.to.node) {
    throw InvalidParameter("to", owner + " to = " + spec.to.name + ": must differ from node = " + spec.node.name);
  }
  RequireFinite(owner, "q0", spec.node.q0);
  if (!spec.to.is_ground()) RequireFinite(owner, "q0", spec.to.q0);
  RequireFinite(owner, "point", spec.point, "m", "point");
  if (spec.driven && spec.type != JointType::kRevolute && spec.type != JointType::kPrismatic) {
    throw InvalidParameter("angle", owner + ": only revolute (angle) and prismatic (distance) joints are driven");
  }
  const JointSide& i = spec.node;
  const JointSide& j = spec.to;
  std::vector<int> nodes{i.node};
  if (!j.is_ground()) nodes.push_back(j.node);

  const Vec3 a = UnitAxis(spec.axis, "axis", owner);
  const Vec3 b1 = Perpendicular(a), b2 = a.cross(b1);
  const NodalCombination p_i = MarkerPoint(i, spec.point, 0), p_j = MarkerPoint(j, spec.point, 1);
  const NodalCombination separation = Combine(p_i, 1.0, p_j, -1.0);
  const auto direction = [&](const JointSide& side, const Vec3& d) {
    return MarkerDirection(side, d, &side == &i ? 0 : 1);
  };

  std::vector<BilinearRow> rows;
  const auto spherical = [&] {
    for (int k = 0; k < 3; ++k) rows.push_back(Dot(separation, Constant(Vec3::Unit(k))));
  };
  // One beam side and one rigid (or ground) side: the beam side carries section directions,
  // never its tangent r_x. The section side of a fixed joint is that beam side (node by default).
  // The axis a sits on the beam when it crosses the beam's tangent (a section direction there),
  // on the other side when it runs along it (the beam then carries b1, b2, its section plane).
  const bool only_to_is_beam = j.beam && !i.beam, only_node_is_beam = i.beam && !j.beam;
  const auto along_tangent = [&](const JointSide& s) {
    return std::abs(a.dot(s.q0.segment<3>(kSlopeX).normalized())) >= kAlongTangentCosine;
  };
  const bool swap = (only_to_is_beam && !along_tangent(j)) || (only_node_is_beam && along_tangent(i));
  const JointSide& on_axis = swap ? j : i;
  const JointSide& across = swap ? i : j;
  const auto axis_rows = [&] {
    rows.push_back(Dot(direction(on_axis, a), direction(across, b1)));
    rows.push_back(Dot(direction(on_axis, a), direction(across, b2)));
  };
  const auto lateral = [&] {
    rows.push_back(Dot(separation, direction(j, b1)));
    rows.push_back(Dot(separation, direction(j, b2)));
  };
  std::string geometry = " at " + FormatVector(spec.point) + " m";
  switch (spec.type) {
    case JointType::kSpherical: spherical(); break;
    case JointType::kRevolute:
      spherical();
      axis_rows();
      geometry += " about " + FormatVector(a);
      break;
    case JointType::kCylindrical:
      lateral();
      axis_rows();
      geometry += " along " + FormatVector(a);
      break;
    case JointType::kPrismatic:
      lateral();
      axis_rows();
      rows.push_back(Dot(direction(i, b1), direction(j, b2)));
      geometry += " along " + FormatVector(a);
      break;
    case JointType::kUniversal: {
      const Vec3 a2 = UnitAxis(spec.axis2, "axis2", owner);
      if (!(std::abs(a.dot(a2)) <= kPerpendicularTolerance)) {
        throw InvalidParameter("axis2", owner + " axis2 = " + FormatVector(spec.axis2) +
                                            " (dimensionless): must be perpendicular to axis = " +
                                            FormatVector(spec.axis) + " (|cos| = " + FormatNumber(std::abs(a.dot(a2))) +
                                            " > " + FormatNumber(kPerpendicularTolerance) + ")");
      }
      spherical();
      rows.push_back(Dot(direction(i, a), direction(j, a2)));
      geometry += " axes " + FormatVector(a) + ", " + FormatVector(a2);
      break;
    }
    case JointType::kFixed: {
      // The section side's reference r_y, r_z (its section plane) against directions on the
      // other side perpendicular to them at the reference.
      spherical();
      const JointSide& s = only_to_is_beam ? j : i;
      const JointSide& o = only_to_is_beam ? i : j;
      const Vec3 y = s.q0.segment<3>(kSlopeY).normalized(), z = s.q0.segment<3>(kSlopeZ).normalized();
      const Vec3 t = y.cross(z).normalized(), y_o = z.cross(t);
      rows.push_back(Dot(direction(s, y), direction(o, t)));
      rows.push_back(Dot(direction(s, z), direction(o, t)));
      rows.push_back(Dot(direction(s, z), direction(o, y_o)));
      break;
    }
    case JointType::kDistance: {
      // The node's own point (its reference position) at the given length from `point` on `to`.
      const NodalCombination own = MarkerPoint(i, i.q0.head<3>(), 0);
      const NodalCombination d = Combine(own, 1.0, p_j, -1.0);
      const double reference = (i.q0.head<3>() - spec.point).norm();
      const double l = spec.length < 0.0 ? reference : spec.length;
      if (!(std::isfinite(l) && l > 0.0)) {
        throw InvalidParameter("length", owner + " length = " + FormatNumber(l) +
                                             " m: must be > 0 (the node's reference point is " +
                                             FormatNumber(reference) + " m from point)");
      }
      BilinearRow row = Dot(d, d, 0.5 / l);
      row.constant = -0.5 * l;
      rows.push_back(std::move(row));
      geometry = " from " + FormatVector(spec.point) + " m, length " + FormatNumber(l) + " m";
      break;
    }
  }
  if (spec.driven && spec.type == JointType::kRevolute) {
    BilinearRow row;
    row.terms.push_back({1.0, direction(i, b1), direction(j, b1)});
    row.terms.push_back({1.0, direction(i, b1), direction(j, b2)});
    row.motion = RowMotion::kAngle;
    rows.push_back(std::move(row));
    geometry += ", angle " + spec.drive.Describe() + " rad";
  } else if (spec.driven) {
    BilinearRow row = Dot(separation, direction(j, a));
    row.motion = RowMotion::kOffset;
    rows.push_back(std::move(row));
    geometry += ", distance " + spec.drive.Describe() + " m";
  }
  return std::make_unique<BilinearConstraint>(kind, owner + " of " + i.name + " to " + j.name + geometry,
                                              std::move(nodes), std::move(rows),
                                              spec.driven ? spec.drive : TimeFunction{}, spec.driven ? 1.0 : 0.0);
}

}  // namespace ancf
