// Roller: Phi_i = r_c(i) - p_c(i), Phi_q = I (one column per fixed component), gamma = 0.
#include "constraints/roller.hpp"

#include <stdexcept>

#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

// The fixed components in ascending order; throw if none is fixed.
std::vector<int> FixedComponents(std::array<bool, 3> fixed) {
  std::vector<int> components;
  for (int c = 0; c < 3; ++c) {
    if (fixed[static_cast<std::size_t>(c)]) components.push_back(c);
  }
  if (components.empty()) {
    throw std::invalid_argument("roller fixed = (false,false,false): must fix at least one position component");
  }
  return components;
}

// Global dofs of the fixed position components of node.
std::vector<int> ComponentDofs(int node, const std::vector<int>& components) {
  std::vector<int> dofs;
  for (int c : components) dofs.push_back(NodeDof(node, kPosition + c));
  return dofs;
}

}  // namespace

Roller::Roller(int node, std::array<bool, 3> fixed, const Vec3& point)
    : Constraint(static_cast<int>(FixedComponents(fixed).size()),
                 ComponentDofs(RequireNode("roller", "node", node), FixedComponents(fixed)), {node}),
      node_(node),
      components_(FixedComponents(fixed)),
      point_(point) {
  RequireFinite("roller", "point p", point_, "m");
}

std::string Roller::Describe() const {
  const char* axis_names = "xyz";
  std::string fixed;
  for (int c : components_) fixed += axis_names[c];
  return "roller at node " + std::to_string(node_) + " fixing " + fixed + " at point " + FormatVector(point_) + " m";
}

void Roller::CalcPhi(const ConstVecRef& x, const Instant&, VecRef phi) const {
  for (int i = 0; i < size(); ++i) phi(i) = x(i) - point_(components_[static_cast<std::size_t>(i)]);
}

void Roller::CalcJacobian(const ConstVecRef&, const Instant&, MatRef G) const { G.setIdentity(); }

void Roller::CalcGamma(const ConstVecRef&, const ConstVecRef&, const Instant&, VecRef gamma) const {
  gamma.setZero();
}

}  // namespace ancf
