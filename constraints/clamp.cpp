// Clamp: Phi = x - q0, Phi_q = I (12 x 12), gamma = 0.
#include "constraints/clamp.hpp"

#include "engine/model/dofs.hpp"

namespace ancf {

Clamp::Clamp(int node, const NodeVector& q0)
    : Constraint(kNodeDofs, NodeDofRange(RequireNode("clamp", "node", node), 0, kNodeDofs), {node}),
      node_(node),
      q0_(q0) {
  RequireFinite("clamp", "q0", q0_);
}

std::string Clamp::Describe() const { return "clamp at node " + std::to_string(node_); }

void Clamp::CalcPhi(const ConstVecRef& x, const Instant&, VecRef phi) const { phi = x - q0_; }

void Clamp::CalcJacobian(const ConstVecRef&, const Instant&, MatRef G) const { G.setIdentity(); }

void Clamp::CalcGamma(const ConstVecRef&, const ConstVecRef&, const Instant&, VecRef gamma) const {
  gamma.setZero();
}

}  // namespace ancf
