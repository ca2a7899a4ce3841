// Weld of two nodes (DESIGN §3.5): all 12 coordinates equal,
//   Phi = q_a - q_b   (12 equations: 3 in m, 9 dimensionless), x = the lower-numbered node's 12
// coordinates, then the other's.
#pragma once

#include <string>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

class NodeWeld final : public Constraint {
 public:
  // node_a, node_b >= 0 and distinct.
  NodeWeld(int node_a, int node_b);

  std::string kind() const override { return "weld"; }
  std::string Describe() const override;
  bool is_linear() const override { return true; }

  void CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const override;
  void CalcJacobian(const ConstVecRef& x, const Instant& at, MatRef G) const override;
  void CalcGamma(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, VecRef gamma) const override;

 private:
  int node_a_;
  int node_b_;
  // Offsets of q_a and q_b inside x (0 or 12).
  int offset_a_;
  int offset_b_;
};

}  // namespace ancf
