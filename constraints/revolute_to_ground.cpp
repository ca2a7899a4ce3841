// Revolute joint to ground: Phi = [r - p; t1 . r_k; t2 . r_k], constant Phi_q = [I 0; 0 t1^T; 0 t2^T].
#include "constraints/revolute_to_ground.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "engine/base/format.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

constexpr const char* kOwner = "revolute joint";

// n / |n|; throw unless n is finite and nonzero.
Vec3 UnitAxis(const Vec3& axis) {
  if (!axis.allFinite() || axis.norm() == 0.0) {
    throw std::invalid_argument(std::string(kOwner) + " axis n = " + FormatVector(axis) +
                                " (dimensionless): must be a nonzero finite vector");
  }
  return axis.normalized();
}

// Offset (kSlopeX, kSlopeY or kSlopeZ) of the first nonzero gradient of q0 parallel to the axis,
// |r_k x n| <= kParallelTolerance |r_k| with n = axis / |axis|; throw if there is none.
int AxialGradient(const NodeVector& q0, const Vec3& axis) {
  RequireFinite(kOwner, "q0", q0);
  const Vec3 n = UnitAxis(axis);
  for (int offset : {kSlopeX, kSlopeY, kSlopeZ}) {
    const Vec3 r_k = q0.segment<3>(offset);
    const double length = r_k.norm();
    if (length > 0.0 && r_k.cross(n).norm() <= RevoluteToGround::kParallelTolerance * length) return offset;
  }
  throw std::invalid_argument(std::string(kOwner) + " axis n = " + FormatVector(axis) +
                              " (dimensionless): no gradient r_x, r_y, r_z of q0 is parallel to it within relative tolerance " +
                              FormatNumber(RevoluteToGround::kParallelTolerance));
}

// Dofs [r, r_k] of node, ascending since the position comes first.
std::vector<int> RevoluteDofs(int node, int gradient) {
  std::vector<int> dofs = NodeDofRange(node, kPosition, 3);
  const std::vector<int> slope = NodeDofRange(node, gradient, 3);
  dofs.insert(dofs.end(), slope.begin(), slope.end());
  return dofs;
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

RevoluteToGround::RevoluteToGround(int node, const NodeVector& q0, const Vec3& point, const Vec3& axis)
    : Constraint(5, RevoluteDofs(RequireNode(kOwner, "node", node), AxialGradient(q0, axis)), {node}),
      node_(node),
      point_(point),
      n_(UnitAxis(axis)),
      gradient_(AxialGradient(q0, axis)),
      t1_(Perpendicular(n_)),
      t2_(n_.cross(t1_)) {
  RequireFinite(kOwner, "point p", point_, "m");
}

std::string RevoluteToGround::Describe() const {
  const char* gradient_names[] = {"r_x", "r_y", "r_z"};
  return "revolute joint at node " + std::to_string(node_) + " to ground point " + FormatVector(point_) +
         " m about axis " + FormatVector(n_) + " (" + gradient_names[(gradient_ - kSlopeX) / 3] + " kept parallel)";
}

void RevoluteToGround::CalcPhi(const ConstVecRef& x, const Instant&, VecRef phi) const {
  // Position fixed.
  phi.head<3>() = x.head<3>() - point_;
  // Gradient components across the axis vanish.
  phi(3) = t1_.dot(x.tail<3>());
  phi(4) = t2_.dot(x.tail<3>());
}

void RevoluteToGround::CalcJacobian(const ConstVecRef&, const Instant&, MatRef G) const {
  G.setZero();
  G.topLeftCorner<3, 3>().setIdentity();
  G.block<1, 3>(3, 3) = t1_.transpose();
  G.block<1, 3>(4, 3) = t2_.transpose();
}

void RevoluteToGround::CalcGamma(const ConstVecRef&, const ConstVecRef&, const Instant&, VecRef gamma) const {
  gamma.setZero();
}

}  // namespace ancf
