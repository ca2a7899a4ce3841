// Clamp: all 12 coordinates of a node fixed at their reference values (DESIGN §3.5),
//   Phi = x - q0   (12 equations: 3 in m, 9 dimensionless), x = q[12 n .. 12 n + 11].
#pragma once

#include <string>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

class Clamp final : public Constraint {
 public:
  // node >= 0; q0 [m, -, -, -] the fixed nodal coordinates, finite.
  Clamp(int node, const NodeVector& q0);

  std::string kind() const override { return "clamp"; }
  std::string Describe() const override;
  bool is_linear() const override { return true; }

  void CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const override;
  void CalcJacobian(const ConstVecRef& x, const Instant& at, MatRef G) const override;
  void CalcGamma(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, VecRef gamma) const override;

 private:
  int node_;
  NodeVector q0_;
};

}  // namespace ancf
