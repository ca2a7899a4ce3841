// Revolute joint to ground: Phi = [r - p; t1 . r_k; t2 . r_k], constant Phi_q = [I 0; 0 t1^T; 0 t2^T].
#include "constraints/revolute_to_ground.hpp"

#include <stdexcept>

#include <Eigen/Geometry>

#include "constraints/linear_constraint.hpp"
#include "engine/base/errors.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

constexpr const char* kOwner = "revolute joint";

// n / |n|; throw unless n is finite and nonzero.
Vec3 UnitAxis(const Vec3& axis) {
  if (!axis.allFinite() || axis.norm() == 0.0) {
    throw InvalidParameter("axis", std::string(kOwner) + " axis n = " + FormatVector(axis) +
                                       " (dimensionless): must be a nonzero finite vector");
  }
  return axis.normalized();
}

// Offset (kSlopeX, kSlopeY or kSlopeZ) of the first nonzero gradient of q0 parallel to the unit
// axis n, |r_k x n| <= kRevoluteParallelTolerance |r_k|; throw if there is none.
int AxialGradient(const NodeVector& q0, const Vec3& n, const Vec3& axis) {
  for (int offset : {kSlopeX, kSlopeY, kSlopeZ}) {
    const Vec3 r_k = q0.segment<3>(offset);
    const double length = r_k.norm();
    if (length > 0.0 && r_k.cross(n).norm() <= kRevoluteParallelTolerance * length) return offset;
  }
  throw InvalidParameter(
      "axis", std::string(kOwner) + " axis n = " + FormatVector(axis) +
                  " (dimensionless): no gradient r_x, r_y, r_z of q0 is parallel to it within relative tolerance " +
                  FormatNumber(kRevoluteParallelTolerance));
}

// A unit vector perpendicular to the unit n: the coordinate axis least aligned with n, with its
// n component removed.
Vec3 Perpendicular(const Vec3& n) {
  Eigen::Index least = 0;
  n.cwiseAbs().minCoeff(&least);
  const Vec3 e = Vec3::Unit(least);
  return (e - e.dot(n) * n).normalized();
}

}  // namespace

std::unique_ptr<Constraint> MakeRevoluteToGround(int node, const NodeVector& q0, const Vec3& point, const Vec3& axis) {
  RequireNode(kOwner, "node", node);
  RequireFinite(kOwner, "q0", q0);
  const Vec3 n = UnitAxis(axis);
  const int gradient = AxialGradient(q0, n, axis);
  RequireFinite(kOwner, "point p", point, "m", "point");
  const Vec3 t1 = Perpendicular(n), t2 = n.cross(t1);
  // Rows: the position fixed, the gradient's components across the axis zero.
  std::vector<int> dofs = NodeDofRange(node, kPosition, 3);
  const std::vector<int> slope = NodeDofRange(node, gradient, 3);
  dofs.insert(dofs.end(), slope.begin(), slope.end());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(5, 6);
  A.topLeftCorner<3, 3>().setIdentity();
  A.block<1, 3>(3, 3) = t1.transpose();
  A.block<1, 3>(4, 3) = t2.transpose();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(5);
  c.head<3>() = point;
  const char* gradient_names[] = {"r_x", "r_y", "r_z"};
  return std::make_unique<LinearConstraint>("revolute",
                                            "revolute joint at node " + std::to_string(node) + " to ground point " +
                                                FormatVector(point) + " m about axis " + FormatVector(n) + " (" +
                                                gradient_names[(gradient - kSlopeX) / 3] + " kept parallel)",
                                            std::move(dofs), std::vector<int>{node}, std::move(A), std::move(c));
}

}  // namespace ancf
