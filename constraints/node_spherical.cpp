// Node-to-node spherical joint: Phi = r_a - r_b, Phi_q = [I, -I] in the columns of a and b, gamma = 0.
#include "constraints/node_spherical.hpp"

#include "engine/model/dofs.hpp"

namespace ancf {

std::unique_ptr<Constraint> MakeNodeSpherical(int node_a, int node_b) {
  constexpr const char* kOwner = "node spherical joint";
  RequireNode(kOwner, "node_a", node_a);
  RequireDistinct(kOwner, node_a, RequireNode(kOwner, "node_b", node_b));
  return MakeNodeEquality("node-spherical",
                          "spherical joint between nodes " + std::to_string(node_a) + " and " + std::to_string(node_b),
                          node_a, node_b, kPosition, 3);
}

}  // namespace ancf
