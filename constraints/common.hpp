// Shared by the constraint kinds: the 12 coordinates of one node as a type, the checks of their
// arguments (the message names parameter, value and unit), coordinate lists, and the equality of
// coordinates of two nodes that the node-to-node kinds are.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "engine/base/format.hpp"
#include "engine/base/types.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

// One node's coordinates [r (m), r_x (-), r_y (-), r_z (-)].
using NodeVector = Eigen::Matrix<double, kNodeDofs, 1>;

// Return node; throw "<owner> <name> = <node>: must be a node index >= 0" if node < 0.
int RequireNode(std::string_view owner, std::string_view name, int node);

// Throw "<owner> <name> = (x,y,z) <unit>: must be finite" unless every entry is finite.
// The error is an InvalidParameter with key (the model file's key of the argument, "" if none).
void RequireFinite(std::string_view owner, std::string_view name, const Vec3& v, std::string_view unit,
                   std::string_view key = {});

// Throw "<owner> <name> component <c> = <value> <unit>: must be finite" for the first
// non-finite one of the 12 nodal coordinates.
void RequireFinite(std::string_view owner, std::string_view name, const NodeVector& q);

// Return node_b; throw "<owner> node_b = <b>: must differ from node_a = <a>" if they are equal.
int RequireDistinct(std::string_view owner, int node_a, int node_b);

// Unit of nodal coordinate component c: "m" for the position (c = 0..2), "(dimensionless)" for
// the gradients.
std::string_view CoordinateUnit(int component);

// Dofs of the coordinates first .. first + count - 1 of two distinct nodes, the lower node's
// block first so that the list is ascending.
std::vector<int> NodePairDofs(int node_a, int node_b, int first, int count);

// Global indices NodeDof(node, first) .. NodeDof(node, first + count - 1), ascending.
std::vector<int> NodeDofRange(int node, int first, int count);

// Coordinates first .. first + count - 1 of two distinct nodes equal:
//   Phi = x_a - x_b,   Phi_q = [I, -I] in the columns of a and b,
// x = the lower-numbered node's coordinates, then the other's.
std::unique_ptr<Constraint> MakeNodeEquality(std::string kind, std::string description, int node_a, int node_b,
                                             int first, int count);

}  // namespace ancf
