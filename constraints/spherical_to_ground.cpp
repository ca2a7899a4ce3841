// Spherical joint to ground: Phi = r - p, Phi_q = I (3 x 3), gamma = 0.
#include "constraints/spherical_to_ground.hpp"

#include "constraints/linear_constraint.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {

std::unique_ptr<Constraint> MakeSphericalToGround(int node, const Vec3& point) {
  RequireNode("spherical joint", "node", node);
  RequireFinite("spherical joint", "point p", point, "m", "point");
  return std::make_unique<LinearConstraint>(
      "spherical", "spherical joint at node " + std::to_string(node) + " to ground point " + FormatVector(point) + " m",
      NodeDofRange(node, kPosition, 3), std::vector<int>{node}, Eigen::MatrixXd::Identity(3, 3), point);
}

}  // namespace ancf
