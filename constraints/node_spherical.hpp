// Node-to-node spherical joint (DESIGN §3.5): two nodes share their position,
//   Phi = r_a - r_b   (3 equations, m), x = positions of the lower-numbered node, then the other.
#pragma once

#include <string>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

class NodeSpherical final : public Constraint {
 public:
  // node_a, node_b >= 0 and distinct.
  NodeSpherical(int node_a, int node_b);

  std::string kind() const override { return "node-spherical"; }
  std::string Describe() const override;
  bool is_linear() const override { return true; }

  void CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const override;
  void CalcJacobian(const ConstVecRef& x, const Instant& at, MatRef G) const override;
  void CalcGamma(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, VecRef gamma) const override;

 private:
  int node_a_;
  int node_b_;
  // Offsets of r_a and r_b inside x (0 or 3).
  int offset_a_;
  int offset_b_;
};

}  // namespace ancf
