// Torsion lock at a node (DESIGN §3.5): the section slope r_y may not turn about the beam axis,
//   Phi = r_y . z0,   z0 = r_z(q0) / |r_z(q0)|   (1 equation, dimensionless),
// which for a beam along x with section axes e_y, e_z is (r_y)_z = 0. x = r_y only.
#pragma once

#include <string>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

class TorsionLock final : public Constraint {
 public:
  // node >= 0; q0 [m, -, -, -] the reference nodal coordinates, finite, with r_z != 0.
  TorsionLock(int node, const NodeVector& q0);

  std::string kind() const override { return "torsion-lock"; }
  std::string Describe() const override;
  bool is_linear() const override { return true; }

  // The unit normal z0 [-] that r_y must stay perpendicular to.
  const Vec3& normal() const { return z0_; }

  void CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const override;
  void CalcJacobian(const ConstVecRef& x, const Instant& at, MatRef G) const override;
  void CalcGamma(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, VecRef gamma) const override;

 private:
  int node_;
  Vec3 z0_;
};

}  // namespace ancf
