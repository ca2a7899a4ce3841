// Weld: Phi = q_a - q_b, Phi_q = [I, -I] in the columns of a and b (12 x 24), gamma = 0.
#include "constraints/node_weld.hpp"

#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

constexpr const char* kOwner = "weld";

}  // namespace

NodeWeld::NodeWeld(int node_a, int node_b)
    : Constraint(kNodeDofs,
                 NodePairDofs(RequireNode(kOwner, "node_a", node_a),
                              RequireDistinct(kOwner, node_a, RequireNode(kOwner, "node_b", node_b)), 0, kNodeDofs),
                 {node_a, node_b}),
      node_a_(node_a),
      node_b_(node_b),
      offset_a_(node_a < node_b ? 0 : kNodeDofs),
      offset_b_(node_a < node_b ? kNodeDofs : 0) {}

std::string NodeWeld::Describe() const {
  return "weld between nodes " + std::to_string(node_a_) + " and " + std::to_string(node_b_);
}

void NodeWeld::CalcPhi(const ConstVecRef& x, const Instant&, VecRef phi) const {
  phi = x.segment<kNodeDofs>(offset_a_) - x.segment<kNodeDofs>(offset_b_);
}

void NodeWeld::CalcJacobian(const ConstVecRef&, const Instant&, MatRef G) const {
  G.setZero();
  G.block<kNodeDofs, kNodeDofs>(0, offset_a_).setIdentity();
  G.block<kNodeDofs, kNodeDofs>(0, offset_b_) = -Eigen::Matrix<double, kNodeDofs, kNodeDofs>::Identity();
}

void NodeWeld::CalcGamma(const ConstVecRef&, const ConstVecRef&, const Instant&, VecRef gamma) const {
  gamma.setZero();
}

}  // namespace ancf
