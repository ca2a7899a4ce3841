// The force element interface (see force_element.hpp).
#include "engine/model/force_element.hpp"

#include <stdexcept>
#include <utility>

#include "engine/model/dofs.hpp"

namespace ancf {

ForceElement::ForceElement(std::string kind, std::string description, std::vector<int> nodes)
    : kind_(std::move(kind)), description_(std::move(description)), nodes_(std::move(nodes)) {
  if (nodes_.empty() || nodes_.size() > 2 || (nodes_.size() == 2 && nodes_[0] == nodes_[1])) {
    throw std::logic_error(description_ + ": a force element acts on one node or two distinct ones");
  }
  for (int node : nodes_) {
    for (int i = 0; i < kNodeDofs; ++i) dofs_.push_back(NodeDof(node, i));
  }
}

}  // namespace ancf
