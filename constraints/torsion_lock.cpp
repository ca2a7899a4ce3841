// Torsion lock: Phi = z0 . r_y, Phi_q = z0^T (1 x 3), gamma = 0.
#include "constraints/torsion_lock.hpp"

#include <stdexcept>

#include "constraints/linear_constraint.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {

std::unique_ptr<Constraint> MakeTorsionLock(int node, const NodeVector& q0) {
  RequireNode("torsion lock", "node", node);
  // z0 = r_z(q0) normalized.
  RequireFinite("torsion lock", "q0", q0);
  const Vec3 r_z = q0.segment<3>(kSlopeZ);
  if (r_z.norm() == 0.0) {
    throw std::invalid_argument("torsion lock q0 slope r_z = " + FormatVector(r_z) +
                                " (dimensionless): must be a nonzero vector");
  }
  const Vec3 z0 = r_z.normalized();
  return std::make_unique<LinearConstraint>(
      "torsion-lock", "torsion lock at node " + std::to_string(node) + " (r_y . " + FormatVector(z0) + " = 0)",
      NodeDofRange(node, kSlopeY, 3), std::vector<int>{node}, Eigen::MatrixXd(z0.transpose()),
      Eigen::VectorXd::Zero(1));
}

}  // namespace ancf
