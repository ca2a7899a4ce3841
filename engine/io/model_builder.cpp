// Model files, building: an ancf::Model from a validated description, bodies, joints and loads
// in file order through their registry entries (model_kinds.hpp), every NodeRef resolved.
#include <stdexcept>

#include "engine/io/json_reader.hpp"
#include "engine/io/model_file.hpp"
#include "engine/io/model_kinds.hpp"

namespace ancf {
namespace {

using json_io::Fail;
using json_io::Item;
using json_io::Prefixed;

// Global node of ref in the bodies built so far, -1 for ground.
int NodeOf(const Model& model, const NodeRef& ref, const std::string& path) {
  return ref.is_ground() ? -1 : ResolveNode(model, ref, path);
}

}  // namespace

int ResolveNode(const Model& model, const NodeRef& ref, const std::string& path) {
  if (ref.is_ground()) Fail(path, "'ground' is not a body node");
  for (const Body& body : model.bodies()) {
    if (body.name != ref.body) continue;
    const int count = static_cast<int>(body.nodes.size());
    const int index = ref.where == NodeRef::Where::kStart ? 0
                      : ref.where == NodeRef::Where::kEnd ? count - 1
                                                          : ref.index;
    if (index < 0 || index >= count) {
      Fail(path, std::string("'") + ref.ToString() + "': node index " + std::to_string(index) +
                     " out of range (body '" + ref.body + "' has nodes 0.." + std::to_string(count - 1) + ")");
    }
    return body.nodes[static_cast<std::size_t>(index)];
  }
  Fail(path, std::string("'") + ref.ToString() + "': no body named '" + ref.body + "'");
}

BuiltModel BuildModel(const ModelFile& f) {
  ValidateModelFile(f);
  BuiltModel built;
  Model& model = built.model;
  // Bodies in file order, each with its material.
  for (std::size_t i = 0; i < f.bodies.size(); ++i) {
    TaperedBeamSpec spec = f.bodies[i].spec;
    for (const MaterialEntry& m : f.materials) {
      if (m.name == f.bodies[i].material) spec.material = m.material;
    }
    Prefixed(Item("bodies", i), [&]() { model.AddTaperedBeam(spec); });
  }
  // Joints in file order.
  for (std::size_t i = 0; i < f.joints.size(); ++i) {
    const JointEntry& e = f.joints[i];
    const std::string path = Item("joints", i);
    const JointContext context{model, NodeOf(model, e.node, path + ".node"), NodeOf(model, e.other, path + ".to")};
    std::unique_ptr<Constraint> c;
    Prefixed(path, [&]() { c = FindKind(JointKinds(), e.kind)->build(e, context); });
    built.joint_constraint.push_back(model.AddConstraint(std::move(c)));
  }
  // Loads in file order.
  for (std::size_t i = 0; i < f.loads.size(); ++i) {
    const LoadEntry& l = f.loads[i];
    const std::string path = Item("loads", i);
    const int node = NodeOf(model, l.node, path + ".node");
    Prefixed(path, [&]() { FindKind(LoadKinds(), l.kind)->build(l, node, model); });
  }
  Prefixed("model", [&]() { model.Validate(); });
  // Probe targets.
  for (std::size_t i = 0; i < f.outputs.probes.size(); ++i) {
    const ProbeEntry& p = f.outputs.probes[i];
    const ProbeKind::Target target = FindKind(ProbeKinds(), p.kind)->target;
    int node = -1, constraint = -1;
    if (target == ProbeKind::Target::kJoint) {
      for (std::size_t k = 0; k < f.joints.size(); ++k) {
        if (f.joints[k].name == p.joint) constraint = built.joint_constraint[k];
      }
    } else if (target == ProbeKind::Target::kNode) {
      node = NodeOf(model, p.node, Item("outputs.probes", i) + ".node");
    }
    built.probe_node.push_back(node);
    built.probe_constraint.push_back(constraint);
  }
  return built;
}

}  // namespace ancf
