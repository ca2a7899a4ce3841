// Torsion lock: Phi = z0 . r_y, Phi_q = z0^T (1 x 3), gamma = 0.
#include "constraints/torsion_lock.hpp"

#include <stdexcept>

#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

// z0 = r_z(q0) normalized; throw if q0 is not finite or r_z is zero.
Vec3 UnitSlopeZ(const NodeVector& q0) {
  RequireFinite("torsion lock", "q0", q0);
  const Vec3 r_z = q0.segment<3>(kSlopeZ);
  if (r_z.norm() == 0.0) {
    throw std::invalid_argument("torsion lock q0 slope r_z = " + FormatVector(r_z) +
                                " (dimensionless): must be a nonzero vector");
  }
  return r_z.normalized();
}

}  // namespace

TorsionLock::TorsionLock(int node, const NodeVector& q0)
    : Constraint(1, NodeDofRange(RequireNode("torsion lock", "node", node), kSlopeY, 3), {node}),
      node_(node),
      z0_(UnitSlopeZ(q0)) {}

std::string TorsionLock::Describe() const {
  return "torsion lock at node " + std::to_string(node_) + " (r_y . " + FormatVector(z0_) + " = 0)";
}

void TorsionLock::CalcPhi(const ConstVecRef& x, const Instant&, VecRef phi) const { phi(0) = z0_.dot(x); }

void TorsionLock::CalcJacobian(const ConstVecRef&, const Instant&, MatRef G) const { G.row(0) = z0_.transpose(); }

void TorsionLock::CalcGamma(const ConstVecRef&, const ConstVecRef&, const Instant&, VecRef gamma) const {
  gamma.setZero();
}

}  // namespace ancf
