// Argument checks, coordinate lists and the node-to-node equality shared by the constraint kinds.
#include "constraints/common.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "constraints/linear_constraint.hpp"
#include "engine/base/errors.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {

int RequireNode(std::string_view owner, std::string_view name, int node) {
  if (node >= 0) return node;
  throw std::invalid_argument(std::string(owner) + " " + std::string(name) + " = " + std::to_string(node) +
                              ": must be a node index >= 0");
}

void RequireFinite(std::string_view owner, std::string_view name, const Vec3& v, std::string_view unit,
                   std::string_view key) {
  if (v.allFinite()) return;
  throw InvalidParameter(std::string(key), std::string(owner) + " " + std::string(name) + " = " + FormatVector(v) +
                                               " " + std::string(unit) + ": must be finite");
}

void RequireFinite(std::string_view owner, std::string_view name, const NodeVector& q) {
  // Report the first non-finite coordinate by its component index and unit.
  for (int c = 0; c < kNodeDofs; ++c) {
    if (std::isfinite(q(c))) continue;
    throw std::invalid_argument(std::string(owner) + " " + std::string(name) + " component " + std::to_string(c) +
                                " = " + FormatNumber(q(c)) + " " + std::string(CoordinateUnit(c)) + ": must be finite");
  }
}

int RequireDistinct(std::string_view owner, int node_a, int node_b) {
  if (node_a != node_b) return node_b;
  throw std::invalid_argument(std::string(owner) + " node_b = " + std::to_string(node_b) +
                              ": must differ from node_a = " + std::to_string(node_a));
}

std::string_view CoordinateUnit(int component) { return component < kSlopeX ? "m" : "(dimensionless)"; }

std::vector<int> NodePairDofs(int node_a, int node_b, int first, int count) {
  std::vector<int> dofs = NodeDofRange(std::min(node_a, node_b), first, count);
  const std::vector<int> upper = NodeDofRange(std::max(node_a, node_b), first, count);
  dofs.insert(dofs.end(), upper.begin(), upper.end());
  return dofs;
}

std::vector<int> NodeDofRange(int node, int first, int count) {
  std::vector<int> dofs(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) dofs[static_cast<std::size_t>(i)] = NodeDof(node, first + i);
  return dofs;
}

std::unique_ptr<Constraint> MakeNodeEquality(std::string kind, std::string description, int node_a, int node_b,
                                             int first, int count) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(count, 2 * count);
  const int offset_a = node_a < node_b ? 0 : count, offset_b = node_a < node_b ? count : 0;
  A.block(0, offset_a, count, count).setIdentity();
  A.block(0, offset_b, count, count) = -Eigen::MatrixXd::Identity(count, count);
  return std::make_unique<LinearConstraint>(
      std::move(kind), std::move(description), NodePairDofs(node_a, node_b, first, count),
      std::vector<int>{node_a, node_b}, std::move(A), Eigen::VectorXd::Zero(count));
}

}  // namespace ancf
