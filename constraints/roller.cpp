// Roller: Phi_i = r_c(i) - p_c(i), Phi_q = I (one column per fixed component), gamma = 0.
#include "constraints/roller.hpp"

#include <stdexcept>

#include "constraints/linear_constraint.hpp"
#include "engine/base/errors.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {

std::unique_ptr<Constraint> MakeRoller(int node, std::array<bool, 3> fixed, const Vec3& point) {
  RequireNode("roller", "node", node);
  // The fixed components in ascending order, their coordinates and target values.
  std::vector<int> dofs;
  std::vector<double> targets;
  std::string names;
  for (int c = 0; c < 3; ++c) {
    if (!fixed[static_cast<std::size_t>(c)]) continue;
    dofs.push_back(NodeDof(node, kPosition + c));
    targets.push_back(point(c));
    names += "xyz"[c];
  }
  if (dofs.empty()) {
    throw InvalidParameter("fix", "roller fixed = (false,false,false): must fix at least one position component");
  }
  RequireFinite("roller", "point p", point, "m", "point");
  const auto n = static_cast<Eigen::Index>(dofs.size());
  return std::make_unique<LinearConstraint>(
      "roller",
      "roller at node " + std::to_string(node) + " fixing " + names + " at point " + FormatVector(point) + " m",
      std::move(dofs), std::vector<int>{node}, Eigen::MatrixXd::Identity(n, n),
      Eigen::Map<const Eigen::VectorXd>(targets.data(), n));
}

}  // namespace ancf
