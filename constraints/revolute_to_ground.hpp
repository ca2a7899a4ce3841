// Revolute joint of a node to ground about a fixed axis n through a point p (DESIGN §3.5).
// The position is fixed and the nodal gradient r_k (k one of x, y, z) that is parallel to n in the
// reference q0 stays parallel to n: its components along two unit vectors t1, t2 with
// (t1, t2, n) orthonormal vanish,
//   Phi = [r - p (3, m);  t1 . r_k (-);  t2 . r_k (-)]   (5 equations), x = [r, r_k].
// The node frame may then only turn about n (and r_k may stretch along n).
#pragma once

#include <string>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

class RevoluteToGround final : public Constraint {
 public:
  // Relative tolerance on |r_k x n| <= kParallelTolerance |r_k| that selects the gradient r_k of
  // q0 parallel to the axis [-].
  static constexpr double kParallelTolerance = 1e-9;

  // node >= 0; q0 [m, -, -, -] the reference nodal coordinates, finite; point p [m], finite;
  // axis n [-] nonzero and finite (normalized here), parallel to one gradient of q0.
  RevoluteToGround(int node, const NodeVector& q0, const Vec3& point, const Vec3& axis);

  std::string kind() const override { return "revolute"; }
  std::string Describe() const override;
  bool is_linear() const override { return true; }

  // Unit axis n [-].
  const Vec3& axis() const { return n_; }
  // Offset of the gradient held parallel to n inside the node's coordinates (kSlopeX/Y/Z).
  int gradient() const { return gradient_; }

  void CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const override;
  void CalcJacobian(const ConstVecRef& x, const Instant& at, MatRef G) const override;
  void CalcGamma(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, VecRef gamma) const override;

 private:
  int node_;
  Vec3 point_;
  Vec3 n_;
  int gradient_;
  Vec3 t1_;
  Vec3 t2_;
};

}  // namespace ancf
