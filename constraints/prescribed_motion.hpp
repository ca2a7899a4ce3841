// Prescribed motion of one nodal coordinate (DESIGN §3.5, rheonomic): coordinate c of a node
// follows q(t) = q0 + s A f(t), so with x = q[12 n + c]
//   Phi = x - q0 - s A f(t),   Phi_t = -s A f'(t),   gamma = -Phi_tt = s A f''(t),
// where s = Instant::scale is the static load factor (1 in dynamics). Units of x, q0 and A: m for
// position components (c = 0..2), dimensionless for gradients (c = 3..11).
#pragma once

#include <string>

#include "engine/model/constraint.hpp"
#include "engine/model/time_function.hpp"

namespace ancf {

class PrescribedMotion final : public Constraint {
 public:
  // node >= 0; component c in 0..11 ([r, r_x, r_y, r_z] order); q0 and amplitude A [m or -],
  // finite; f a valid time function.
  PrescribedMotion(int node, int component, double q0, double amplitude, TimeFunction f);

  std::string kind() const override { return "prescribed"; }
  std::string Describe() const override;
  bool is_linear() const override { return true; }

  // Prescribed value q0 + s A f(t) [m or -].
  double Target(const Instant& at) const;

  void CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const override;
  void CalcJacobian(const ConstVecRef& x, const Instant& at, MatRef G) const override;
  void CalcPhiT(const ConstVecRef& x, const Instant& at, VecRef phi_t) const override;
  void CalcGamma(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, VecRef gamma) const override;

 private:
  int node_;
  int component_;
  double q0_;
  double amplitude_;
  TimeFunction f_;
};

}  // namespace ancf
