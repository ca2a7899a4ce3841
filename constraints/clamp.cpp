// Clamp: Phi = x - q0, Phi_q = I (12 x 12), gamma = 0.
#include "constraints/clamp.hpp"

#include "constraints/linear_constraint.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {

std::unique_ptr<Constraint> MakeClamp(int node, const NodeVector& q0) {
  RequireNode("clamp", "node", node);
  RequireFinite("clamp", "q0", q0);
  return std::make_unique<LinearConstraint>("clamp", "clamp at node " + std::to_string(node),
                                            NodeDofRange(node, 0, kNodeDofs), std::vector<int>{node},
                                            Eigen::MatrixXd::Identity(kNodeDofs, kNodeDofs), q0);
}

}  // namespace ancf
