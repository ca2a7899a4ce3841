// Spherical joint (pin) of a node to a fixed ground point p (DESIGN §3.5):
//   Phi = r - p   (3 equations, m), x = r = q[12 n .. 12 n + 2].
#pragma once

#include <string>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

class SphericalToGround final : public Constraint {
 public:
  // node >= 0; point p [m], finite.
  SphericalToGround(int node, const Vec3& point);

  std::string kind() const override { return "spherical"; }
  std::string Describe() const override;
  bool is_linear() const override { return true; }

  void CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const override;
  void CalcJacobian(const ConstVecRef& x, const Instant& at, MatRef G) const override;
  void CalcGamma(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, VecRef gamma) const override;

 private:
  int node_;
  Vec3 point_;
};

}  // namespace ancf
