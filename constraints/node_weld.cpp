// Weld: Phi = q_a - q_b, Phi_q = [I, -I] in the columns of a and b (12 x 24), gamma = 0.
#include "constraints/node_weld.hpp"

namespace ancf {

std::unique_ptr<Constraint> MakeNodeWeld(int node_a, int node_b) {
  RequireNode("weld", "node_a", node_a);
  RequireDistinct("weld", node_a, RequireNode("weld", "node_b", node_b));
  return MakeNodeEquality("weld", "weld between nodes " + std::to_string(node_a) + " and " + std::to_string(node_b),
                          node_a, node_b, 0, kNodeDofs);
}

}  // namespace ancf
