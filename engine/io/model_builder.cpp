// Model files, building: an ancf::Model from a validated description, bodies, joints and loads
// in file order through their registry entries (model_kinds.hpp), every NodeRef resolved.
#include <stdexcept>

#include <Eigen/Geometry>

#include "engine/io/json_reader.hpp"
#include "engine/io/model_file.hpp"
#include "engine/io/model_kinds.hpp"
#include "engine/model/dofs.hpp"
#include "engine/model/kinematics.hpp"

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
  if (ref.where == NodeRef::Where::kBody) {
    for (const RigidBody& body : model.rigid_bodies()) {
      if (body.name == ref.body) return body.node;
    }
    Fail(path, std::string("'") + ref.ToString() + "': no rigid body named '" + ref.body + "'");
  }
  for (const Body& body : model.bodies()) {
    if (body.name != ref.body) continue;
    const int count = static_cast<int>(body.nodes.size());
    const int index = ref.where == NodeRef::Where::kStart ? 0
                      : ref.where == NodeRef::Where::kEnd ? (body.closed ? 0 : count - 1)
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
  // Bodies in file order, each with its material; their initial velocities, the rigid field
  // v + w x (r - r_ref) on positions and w x X on the gradients or axes.
  std::vector<std::pair<std::vector<int>, const BodyEntry*>> moving;
  for (std::size_t i = 0; i < f.bodies.size(); ++i) {
    const BodyEntry& b = f.bodies[i];
    std::vector<int> nodes;
    if (b.type == BodyType::kRigid) {
      Prefixed(Item("bodies", i), [&]() {
        nodes.push_back(model.rigid_bodies()[static_cast<std::size_t>(model.AddRigidBody(b.rigid))].node);
      });
      model.LabelConstraint(static_cast<int>(model.constraints().size()) - 1, Item("bodies", i));
    } else {
      TaperedBeamSpec spec = b.spec;
      for (const MaterialEntry& m : f.materials) {
        if (m.name == b.material) spec.material = m.material;
      }
      Prefixed(Item("bodies", i),
               [&]() { nodes = model.bodies()[static_cast<std::size_t>(model.AddTaperedBeam(spec))].nodes; });
    }
    if (!b.velocity.isZero() || !b.angular_velocity.isZero()) moving.emplace_back(nodes, &b);
  }
  built.v0 = Eigen::VectorXd::Zero(model.num_dofs());
  built.moving = !moving.empty();
  for (const auto& [nodes, b] : moving) {
    const Vec3 origin = b->type == BodyType::kRigid ? b->rigid.position : b->spec.start;
    for (int node : nodes) {
      const Vec12 q0 = model.node_reference(node);
      built.v0.segment<3>(NodeDof(node, kPosition)) = b->velocity + b->angular_velocity.cross(q0.head<3>() - origin);
      for (int k = 1; k < 4; ++k) {
        built.v0.segment<3>(NodeDof(node, 3 * k)) = b->angular_velocity.cross(q0.segment<3>(3 * k));
      }
    }
  }
  // Joints in file order.
  for (std::size_t i = 0; i < f.joints.size(); ++i) {
    const JointEntry& e = f.joints[i];
    const std::string path = Item("joints", i);
    const JointContext context{model, NodeOf(model, e.node, path + ".node"), NodeOf(model, e.other, path + ".to"),
                               e.node.ToString(), e.other.ToString()};
    std::unique_ptr<Constraint> c;
    Prefixed(path, [&]() { c = FindKind(JointKinds(), e.kind)->build(e, context); });
    const int constraint = model.AddConstraint(std::move(c));
    model.LabelConstraint(constraint, e.name.empty() ? path : path + " '" + e.name + "'");
    built.joint_constraint.push_back(constraint);
    const Vec3 point = e.has_point ? e.point : NodePosition(model.reference(), context.node);
    built.joints.push_back({e.kind, e.driven, constraint, context.node, context.other, point, e.axis});
  }
  // Loads and force elements in file order.
  for (std::size_t i = 0; i < f.loads.size(); ++i) {
    const LoadEntry& l = f.loads[i];
    const std::string path = Item("loads", i);
    const LoadKind* kind = FindKind(LoadKinds(), l.kind);
    const JointEntry* joint = nullptr;
    NodeRef node = l.node, other = l.other;
    for (const JointEntry& e : f.joints) {
      if (!l.joint.empty() && e.name == l.joint) joint = &e;
    }
    if (joint != nullptr) {
      node = joint->node;
      other = joint->other;
    }
    const bool on_node = kind->on_node || joint != nullptr;
    const LoadContext context{{model, on_node ? NodeOf(model, node, path + ".node") : -1,
                               on_node ? NodeOf(model, other, path + ".to") : -1, node.ToString(), other.ToString()},
                              joint};
    Prefixed(path, [&]() { kind->build(l, context, model); });
  }
  Prefixed("model", [&]() { model.Validate(); });
  // Redundant equations at the start.
  const Analysis& a = f.analysis;
  const Instant start = a.type == AnalysisType::kDynamic ? Instant{a.dynamic.t0, 1.0} : Instant{a.statics.time, 0.0};
  if (a.redundant == Redundant::kRemove) {
    built.redundant = RemoveRedundantEquations(model, start, model.reference());
  } else {
    CheckConstraintRank(Assembly(model), start, model.reference());
  }
  // Probe targets.
  for (std::size_t i = 0; i < f.outputs.probes.size(); ++i) {
    const ProbeEntry& p = f.outputs.probes[i];
    const ProbeKind::Target target = FindKind(ProbeKinds(), p.kind)->target;
    int node = -1, joint = -1;
    if (target == ProbeKind::Target::kJoint) {
      for (std::size_t k = 0; k < f.joints.size(); ++k) {
        if (f.joints[k].name == p.joint) joint = static_cast<int>(k);
      }
    } else if (target == ProbeKind::Target::kNode) {
      node = NodeOf(model, p.node, Item("outputs.probes", i) + ".node");
    }
    built.probe_node.push_back(node);
    built.probe_joint.push_back(joint);
  }
  return built;
}

}  // namespace ancf
