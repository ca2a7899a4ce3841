// Node-to-node spherical joint: Phi = r_a - r_b, Phi_q = [I, -I] in the columns of a and b, gamma = 0.
#include "constraints/node_spherical.hpp"

#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

constexpr const char* kOwner = "node spherical joint";
constexpr int kBlock = 3;

}  // namespace

NodeSpherical::NodeSpherical(int node_a, int node_b)
    : Constraint(kBlock,
                 NodePairDofs(RequireNode(kOwner, "node_a", node_a),
                              RequireDistinct(kOwner, node_a, RequireNode(kOwner, "node_b", node_b)), kPosition,
                              kBlock),
                 {node_a, node_b}),
      node_a_(node_a),
      node_b_(node_b),
      offset_a_(node_a < node_b ? 0 : kBlock),
      offset_b_(node_a < node_b ? kBlock : 0) {}

std::string NodeSpherical::Describe() const {
  return "spherical joint between nodes " + std::to_string(node_a_) + " and " + std::to_string(node_b_);
}

void NodeSpherical::CalcPhi(const ConstVecRef& x, const Instant&, VecRef phi) const {
  phi = x.segment<kBlock>(offset_a_) - x.segment<kBlock>(offset_b_);
}

void NodeSpherical::CalcJacobian(const ConstVecRef&, const Instant&, MatRef G) const {
  G.setZero();
  G.block<kBlock, kBlock>(0, offset_a_).setIdentity();
  G.block<kBlock, kBlock>(0, offset_b_) = -Mat3::Identity();
}

void NodeSpherical::CalcGamma(const ConstVecRef&, const ConstVecRef&, const Instant&, VecRef gamma) const {
  gamma.setZero();
}

}  // namespace ancf
