// Spherical joint to ground: Phi = r - p, Phi_q = I (3 x 3), gamma = 0.
#include "constraints/spherical_to_ground.hpp"

#include "engine/model/dofs.hpp"

namespace ancf {

SphericalToGround::SphericalToGround(int node, const Vec3& point)
    : Constraint(3, NodeDofRange(RequireNode("spherical joint", "node", node), kPosition, 3), {node}),
      node_(node),
      point_(point) {
  RequireFinite("spherical joint", "point p", point_, "m");
}

std::string SphericalToGround::Describe() const {
  return "spherical joint at node " + std::to_string(node_) + " to ground point " + FormatVector(point_) + " m";
}

void SphericalToGround::CalcPhi(const ConstVecRef& x, const Instant&, VecRef phi) const { phi = x - point_; }

void SphericalToGround::CalcJacobian(const ConstVecRef&, const Instant&, MatRef G) const { G.setIdentity(); }

void SphericalToGround::CalcGamma(const ConstVecRef&, const ConstVecRef&, const Instant&, VecRef gamma) const {
  gamma.setZero();
}

}  // namespace ancf
