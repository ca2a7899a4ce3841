// The one interface behind which every force element lives (docs/theory.md §4.7): a generalized
// force Q(x, xdot, t) on a fixed list of global coordinates x = q[dofs()] (the nodes' 12 each),
// with its tangent, both parts analytic:
//   CalcForce:   Q                                      dofs().size() entries [N, N m]
//   AddTangent:  H += wK (-dQ/dx) + wC (-dQ/dxdot)       dofs().size() square
//   Energy:      the potential energy it stores [J] (0 for a force that is not conservative).
// The kinds (spring-damper, rotational spring-damper, torque) live in constraints/.
#pragma once

#include <string>
#include <vector>

#include "engine/model/constraint.hpp"

namespace ancf {

// Largest number of coordinates of one force element: two nodes.
inline constexpr int kMaxForceDofs = 24;

class ForceElement {
 public:
  virtual ~ForceElement() = default;
  // Kind name as used in model files ("spring-damper", ...) and a description naming the nodes.
  const std::string& kind() const { return kind_; }
  const std::string& Describe() const { return description_; }
  // Global coordinates (the nodes' 12 each, node by node) and the nodes.
  const std::vector<int>& dofs() const { return dofs_; }
  const std::vector<int>& nodes() const { return nodes_; }

  // Q at (x, xdot, at), overwritten. False when it cannot be evaluated (a spring of zero length,
  // an inverted node frame); Q is then unspecified.
  virtual bool CalcForce(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, VecRef Q) const = 0;
  // H += wK (-dQ/dx) + wC (-dQ/dxdot); false as CalcForce.
  virtual bool AddTangent(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, double wK, double wC,
                          MatRef H) const = 0;
  virtual double Energy(const ConstVecRef& /*x*/) const { return 0.0; }

 protected:
  // nodes: one or two distinct nodes; dofs() are their coordinates in that order.
  ForceElement(std::string kind, std::string description, std::vector<int> nodes);

 private:
  std::string kind_;
  std::string description_;
  std::vector<int> nodes_;
  std::vector<int> dofs_;
};

}  // namespace ancf
