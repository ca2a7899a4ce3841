// Model files, reading: strict JSON (every key known, every value typed) with the kinds from
// their registry (model_kinds.hpp); then ValidateModelFile: the checks that need the whole
// description (names, references) and the values' ranges, by the engine's Validate functions
// with the JSON path put in front.
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "engine/base/format.hpp"
#include "engine/base/names.hpp"
#include "engine/io/json_reader.hpp"
#include "engine/io/model_file.hpp"
#include "engine/io/model_kinds.hpp"

namespace ancf {
namespace {

using json_io::Child;
using json_io::Fail;
using json_io::FailType;
using json_io::Item;
using json_io::json;
using json_io::ObjectReader;
using json_io::PeekChoice;
using json_io::Prefixed;

NodeRef ReadNode(const ObjectReader& r, std::string_view key, bool allow_ground, std::optional<NodeRef> fallback = {}) {
  if (!r.Has(key) && fallback) return *fallback;
  NodeRef ref = ParseNodeRef(r.String(key), r.Path(key));
  if (ref.is_ground() && !allow_ground) Fail(r.Path(key), "'ground' is not allowed here, expected a body node");
  return ref;
}

MaterialEntry ReadMaterial(const json& j, const std::string& path) {
  const ObjectReader r(j, path, {"name", "E", "nu", "rho", "damping"});
  MaterialEntry m;
  m.name = r.String("name");
  if (m.name.empty()) Fail(r.Path("name"), "empty, expected a name");
  m.material.E = r.Number("E", "Pa");
  m.material.nu = r.Number("nu", "-");
  m.material.rho = r.Number("rho", "kg/m3");
  m.material.damping = r.Number("damping", "s", 0.0);
  return m;
}

// The inertia tensor about the centre of mass from [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] [kg m^2].
Mat3 ReadInertia(const ObjectReader& r) {
  const std::vector<double> i = r.Numbers("inertia", "kg m2");
  if (i.size() != 6) {
    Fail(r.Path("inertia"),
         "an array of " + std::to_string(i.size()) + " numbers, expected 6: [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] [kg m2]");
  }
  Mat3 J;
  J << i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2];
  return J;
}

BodyEntry ReadRigidBody(const json& j, const std::string& path) {
  const ObjectReader r(
      j, path,
      {"name", "type", "mass", "inertia", "position", "x_axis", "y_axis", "velocity", "angular_velocity", "visual"});
  BodyEntry b;
  b.type = BodyType::kRigid;
  RigidBodySpec& s = b.rigid;
  s.name = r.String("name");
  b.spec.name = s.name;
  s.mass = r.Number("mass", "kg");
  s.inertia = ReadInertia(r);
  s.position = r.Vector("position", "m", Vec3::Zero());
  s.x_axis = r.Vector("x_axis", "-", Vec3::UnitX());
  s.y_axis = r.Vector("y_axis", "-", Vec3::UnitY());
  b.velocity = r.Vector("velocity", "m/s", Vec3::Zero());
  b.angular_velocity = r.Vector("angular_velocity", "rad/s", Vec3::Zero());
  // The box drawn in ParaView (the only visual shape).
  if (r.Has("visual")) {
    const std::string visual = r.Path("visual");
    PeekChoice(r.Required("visual", ""), visual, "type", {"box"});
    const ObjectReader v(r.Required("visual", ""), visual, {"type", "size", "center"});
    s.visual_size = v.Vector("size", "m");
    s.visual_center = v.Vector("center", "m", Vec3::Zero());
  }
  return b;
}

BodyEntry ReadBody(const json& j, const std::string& path) {
  if (PeekChoice(j, path, "type", {"beam", "rigid"}, "beam") == "rigid") return ReadRigidBody(j, path);
  const ObjectReader r(j, path,
                       {"name", "type", "material", "start", "axis", "y_axis", "length", "shape", "elements", "section",
                        "taper", "formulation", "quadrature", "velocity", "angular_velocity"});
  BodyEntry b;
  TaperedBeamSpec& s = b.spec;
  s.name = r.String("name");
  b.material = r.String("material");
  s.start = r.Vector("start", "m", Vec3::Zero());
  s.axis = r.Vector("axis", "-", Vec3::UnitX());
  s.y_axis = r.Vector("y_axis", "-", Vec3::UnitY());
  // The shape of the axis: a line (the default) or an arc, whose length follows from it.
  if (r.Has("shape")) {
    const json& shape = r.Required("shape", "");
    const std::string path = r.Path("shape");
    const std::string type = PeekChoice(shape, path, "type", {"line", "arc", "nodes"});
    if (type == "nodes") {
      const ObjectReader c(shape, path, {"type", "positions", "tangents", "y_axes"});
      s.shape.kind = BeamShape::Kind::kNodes;
      s.shape.positions = c.Vectors("positions", "m", true);
      s.shape.tangents = c.Vectors("tangents", "-", false);
      s.shape.y_axes = c.Vectors("y_axes", "-", false);
      // The curve's points give its start, axis, length and element count.
      for (const char* key : {"start", "axis", "length"}) {
        if (r.Has(key)) Fail(r.Path(key), "follows from shape.positions for a curve through points (leave it out)");
      }
    } else if (type == "arc") {
      const ObjectReader a(shape, path, {"type", "center", "radius", "angle", "normal"});
      s.shape.kind = BeamShape::Kind::kArc;
      s.shape.radius = a.Number("radius", "m");
      s.shape.angle = a.Number("angle", "rad");
      s.shape.normal = a.Vector("normal", "-");
      b.has_center = a.Has("center");
      b.center = a.Vector("center", "m", Vec3::Zero());
    } else {
      const ObjectReader line(shape, path, {"type"});
    }
  }
  b.has_length = r.Has("length") || s.shape.kind == BeamShape::Kind::kLine;
  s.length = b.has_length ? r.Number("length", "m") : 0.0;
  const bool curve = s.shape.kind == BeamShape::Kind::kNodes;
  s.elements = curve ? r.Integer("elements", static_cast<int>(s.shape.positions.size()) - 1) : r.Integer("elements");
  // Section sides at the start (a0, b0) and the end (a1, b1).
  const ObjectReader sec(r.Required("section", "an object {a0, a1, b0, b1} [m]"), r.Path("section"),
                         {"a0", "a1", "b0", "b1"});
  s.section = Section{sec.Number("a0", "m"), sec.Number("a1", "m"), sec.Number("b0", "m"), sec.Number("b1", "m")};
  s.taper = ParseTaper(r.Choice("taper", NamesOf(kTaperNames), "II"));
  s.formulation = ParseFormulation(r.Choice("formulation", NamesOf(kFormulationNames), "continuum"));
  // Gauss points per direction: an array of 3 integers.
  if (r.Has("quadrature")) {
    const json& q = r.Required("quadrature", "");
    const std::string expected = "an array of 3 integers nx, ny, nz";
    if (!q.is_array() || q.size() != 3) FailType(r.Path("quadrature"), q, expected);
    std::array<int, 3> n{};
    for (std::size_t i = 0; i < 3; ++i) {
      if (!q[i].is_number_integer()) FailType(Item(r.Path("quadrature"), i), q[i], "an integer");
      const long long v = q[i].get<long long>();
      if (v < -2147483647LL || v > 2147483647LL)
        FailType(Item(r.Path("quadrature"), i), q[i], "an integer of at most 9 digits");
      n[i] = static_cast<int>(v);
    }
    s.quadrature = Quadrature{n[0], n[1], n[2]};
  }
  b.velocity = r.Vector("velocity", "m/s", Vec3::Zero());
  b.angular_velocity = r.Vector("angular_velocity", "rad/s", Vec3::Zero());
  return b;
}

JointEntry ReadJoint(const json& j, const std::string& path) {
  const JointKind& kind = *FindKind(JointKinds(), PeekChoice(j, path, "type", KindNames(JointKinds())));
  std::vector<std::string_view> keys = {"type", "name", "node", "to"};
  keys.insert(keys.end(), kind.keys.begin(), kind.keys.end());
  const ObjectReader r(j, path, keys);
  JointEntry e;
  e.kind = std::string(kind.name);
  e.name = r.String("name", std::string());
  e.node = ReadNode(r, "node", false);
  // "to": a second body node, the ground, or either.
  if (kind.partner == Partner::kBody) {
    e.other = ReadNode(r, "to", true);
    if (e.other.is_ground()) {
      Fail(r.Path("to"), "'ground': a " + e.kind + " joint connects two body nodes (use " +
                             std::string(kind.ground_kind) + " for ground)");
    }
  } else {
    e.other = ReadNode(r, "to", true, NodeRef::Ground());
    if (kind.partner == Partner::kGround && !e.other.is_ground())
      Fail(r.Path("to"), "'" + e.other.ToString() + "', a " + e.kind + " joint attaches to 'ground'");
  }
  kind.read(r, e);
  return e;
}

LoadEntry ReadLoad(const json& j, const std::string& path) {
  const LoadKind& kind = *FindKind(LoadKinds(), PeekChoice(j, path, "type", KindNames(LoadKinds())));
  std::vector<std::string_view> keys = {"type"};
  keys.insert(keys.end(), kind.keys.begin(), kind.keys.end());
  const ObjectReader r(j, path, keys);
  LoadEntry l;
  l.kind = std::string(kind.name);
  if (kind.on_node) l.node = ReadNode(r, "node", false);
  if (kind.has_to) l.other = ReadNode(r, "to", true, NodeRef::Ground());
  kind.read(r, l);
  return l;
}

Analysis ReadAnalysis(const json& j, const std::string& path) {
  const std::string type = PeekChoice(j, path, "type", KindNames(AnalysisKinds()));
  return FindKind(AnalysisKinds(), type)->read(j, path);
}

ProbeEntry ReadProbe(const json& j, const std::string& path) {
  const ProbeKind& kind = *FindKind(ProbeKinds(), PeekChoice(j, path, "type", KindNames(ProbeKinds())));
  std::vector<std::string_view> keys = {"type", "name"};
  if (kind.target == ProbeKind::Target::kNode) keys.push_back("node");
  if (kind.target == ProbeKind::Target::kJoint) keys.push_back("joint");
  const ObjectReader r(j, path, keys);
  ProbeEntry p;
  p.kind = std::string(kind.name);
  p.name = r.String("name", std::string());
  if (kind.target == ProbeKind::Target::kNode) p.node = ReadNode(r, "node", false);
  if (kind.target == ProbeKind::Target::kJoint) p.joint = r.String("joint");
  return p;
}

OutputEntry ReadOutputs(const json& j, const std::string& path) {
  const ObjectReader r(j, path, {"summary", "csv", "vtk", "hdf5", "checkpoint", "probes"});
  OutputEntry o;
  o.summary = r.String("summary", o.summary);
  o.csv = r.String("csv", o.csv);
  o.vtk = r.String("vtk", o.vtk);
  o.hdf5 = r.String("hdf5", o.hdf5);
  o.checkpoint = r.String("checkpoint", o.checkpoint);
  if (o.summary.empty()) Fail(r.Path("summary"), "empty, expected a file name");
  if (o.csv.empty()) Fail(r.Path("csv"), "empty, expected a file name");
  const json& probes = r.Array("probes", false, "an array of probes");
  for (std::size_t i = 0; i < probes.size(); ++i) o.probes.push_back(ReadProbe(probes[i], Item(r.Path("probes"), i)));
  return o;
}

const BodyEntry* FindBody(const ModelFile& f, const std::string& name) {
  for (const BodyEntry& b : f.bodies) {
    if (b.name() == name) return &b;
  }
  return nullptr;
}

// Relative agreement of an arc's given length and centre with its radius, angle and normal.
constexpr double kArcConsistency = 1e-9;

const JointEntry* FindJoint(const ModelFile& f, const std::string& name) {
  if (name.empty()) return nullptr;
  for (const JointEntry& j : f.joints) {
    if (j.name == name) return &j;
  }
  return nullptr;
}

// A NodeRef names an existing body and a node index within it.
void CheckNodeRef(const ModelFile& f, const NodeRef& ref, const std::string& path) {
  if (ref.is_ground()) return;
  const BodyEntry* body = FindBody(f, ref.body);
  if (body == nullptr) {
    std::vector<std::string_view> names;
    for (const BodyEntry& b : f.bodies) names.push_back(b.name());
    Fail(path,
         std::string("'") + ref.ToString() + "': no body named '" + ref.body + "' (bodies: " + JoinNames(names) + ")");
  }
  const bool rigid = body->type == BodyType::kRigid;
  if (rigid && ref.where != NodeRef::Where::kBody) {
    Fail(path,
         "'" + ref.ToString() + "': '" + ref.body + "' is a rigid body (one node): name it as '" + ref.body + "'");
  }
  if (!rigid && ref.where == NodeRef::Where::kBody) {
    Fail(path, "'" + ref.ToString() + "': '" + ref.body + "' is a beam: name one of its nodes as '" + ref.body +
                   ":INDEX', '" + ref.body + ":start' or '" + ref.body + ":end'");
  }
  if (ref.where == NodeRef::Where::kIndex && (ref.index < 0 || ref.index > body->spec.elements)) {
    Fail(path, std::string("'") + ref.ToString() + "': node index " + std::to_string(ref.index) +
                   " out of range (body '" + ref.body + "' has nodes 0.." + std::to_string(body->spec.elements) + ")");
  }
}

}  // namespace

BodyEntry BodyEntry::Beam(TaperedBeamSpec spec, std::string material) {
  BodyEntry b;
  b.spec = std::move(spec);
  b.material = std::move(material);
  b.has_length = b.spec.shape.kind == BeamShape::Kind::kLine;  // a curve's follows from its shape
  return b;
}

BodyEntry BodyEntry::Rigid(RigidBodySpec spec) {
  BodyEntry b;
  b.type = BodyType::kRigid;
  b.spec.name = spec.name;
  b.rigid = std::move(spec);
  return b;
}

LoadEntry LoadEntry::Vector(std::string kind, NodeRef node, Vec3 value, TimeFunction function) {
  LoadEntry l;
  l.kind = std::move(kind);
  l.node = std::move(node);
  l.value = value;
  l.function = std::move(function);
  return l;
}

std::string NodeRef::ToString() const {
  switch (where) {
    case Where::kGround: return "ground";
    case Where::kStart: return body + ":start";
    case Where::kEnd: return body + ":end";
    case Where::kIndex: return body + ":" + std::to_string(index);
    case Where::kBody: return body;
  }
  return "ground";
}

NodeRef ParseNodeRef(const std::string& text, const std::string& path) {
  if (text == "ground") return NodeRef::Ground();
  const std::size_t colon = text.rfind(':');
  const std::string expected =
      "', expected \"BEAM:INDEX\", \"BEAM:start\", \"BEAM:end\", a rigid body's name or \"ground\"";
  if (colon == std::string::npos && !text.empty()) return NodeRef::Body(text);
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) Fail(path, "'" + text + expected);
  const std::string body = text.substr(0, colon), where = text.substr(colon + 1);
  if (where == "start") return NodeRef::Start(body);
  if (where == "end") return NodeRef::End(body);
  if (where.size() > 9 || !std::all_of(where.begin(), where.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    Fail(path, "'" + text + expected);
  }
  return NodeRef::Index(body, std::stoi(where));
}

std::string ProbeName(const ProbeEntry& probe, int index) {
  if (!probe.name.empty()) return probe.name;
  // The kind, then its target ("position_beam_end", "reaction_pin", "energy_2").
  std::string name = probe.kind;
  const ProbeKind* kind = FindKind(ProbeKinds(), probe.kind);
  const ProbeKind::Target target = kind ? kind->target : ProbeKind::Target::kNone;
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "_" + std::string.
  if (target == ProbeKind::Target::kJoint) {
    name += '_';
    name += probe.joint;
  } else if (target == ProbeKind::Target::kNode) {
    std::string node = probe.node.ToString();
    std::replace(node.begin(), node.end(), ':', '_');
    name += '_';
    name += node;
  } else if (index > 0) {
    name += '_';
    name += std::to_string(index);
  }
  return name;
}

ModelFile ReadModelFile(const json& j) {
  const ObjectReader top(j, "", {"version", "title", "materials", "bodies", "joints", "loads", "analysis", "outputs"});
  ModelFile f;
  if (top.Has("version")) {
    f.version = top.Integer("version");
    if (f.version != 1 && f.version != kModelFileVersion)
      Fail("version", std::to_string(f.version) + ", expected 1 or " + std::to_string(kModelFileVersion));
  }
  f.title = top.String("title", std::string());
  const json& materials = top.Array("materials", false, "an array of materials");
  for (std::size_t i = 0; i < materials.size(); ++i)
    f.materials.push_back(ReadMaterial(materials[i], Item("materials", i)));
  const json& bodies = top.Array("bodies", true, "an array of bodies");
  for (std::size_t i = 0; i < bodies.size(); ++i) f.bodies.push_back(ReadBody(bodies[i], Item("bodies", i)));
  const json& joints = top.Array("joints", false, "an array of joints");
  for (std::size_t i = 0; i < joints.size(); ++i) f.joints.push_back(ReadJoint(joints[i], Item("joints", i)));
  const json& loads = top.Array("loads", false, "an array of loads");
  for (std::size_t i = 0; i < loads.size(); ++i) f.loads.push_back(ReadLoad(loads[i], Item("loads", i)));
  f.analysis = ReadAnalysis(
      top.Required("analysis", "an object with \"type\": one of " + JoinNames(KindNames(AnalysisKinds()))), "analysis");
  if (top.Has("outputs")) f.outputs = ReadOutputs(top.Required("outputs", ""), "outputs");
  ValidateModelFile(f);
  return f;
}

ModelFile ReadModelFileText(const std::string& text) { return ReadModelFile(json_io::ParseText(text)); }

ModelFile LoadModelFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return ReadModelFileText(text.str());
}

void ValidateModelFile(const ModelFile& f) {
  // Materials and bodies: unique names, known kinds, existing materials, valid values.
  std::set<std::string> names;
  for (std::size_t i = 0; i < f.materials.size(); ++i) {
    if (!names.insert(f.materials[i].name).second) {
      Fail(Item("materials", i) + ".name", "'" + f.materials[i].name + "' is used twice");
    }
    Prefixed(Item("materials", i), [&]() { Validate(f.materials[i].material); });
  }
  if (f.bodies.empty()) Fail("bodies", "[], expected at least one body");
  names.clear();
  for (std::size_t i = 0; i < f.bodies.size(); ++i) {
    const BodyEntry& b = f.bodies[i];
    const std::string path = Item("bodies", i);
    const std::string& name = b.name();
    if (name.empty() || name == "ground" || name.find(':') != std::string::npos) {
      Fail(path + ".name", "'" + name + "', expected a nonempty name without ':' other than 'ground'");
    }
    if (!names.insert(name).second) Fail(path + ".name", "'" + name + "' is used twice");
    if (!b.velocity.allFinite()) Fail(path + ".velocity", FormatVector(b.velocity) + " m/s: must be finite");
    if (!b.angular_velocity.allFinite()) {
      Fail(path + ".angular_velocity", FormatVector(b.angular_velocity) + " rad/s: must be finite");
    }
    if (b.type == BodyType::kRigid) {
      Prefixed(path, [&]() { Validate(b.rigid); });
      continue;
    }
    const bool known = std::any_of(f.materials.begin(), f.materials.end(),
                                   [&](const MaterialEntry& m) { return m.name == b.material; });
    if (!known) {
      std::vector<std::string_view> materials;
      for (const MaterialEntry& m : f.materials) materials.push_back(m.name);
      Fail(path + ".material",
           "'" + b.material + "': no material of that name (materials: " + JoinNames(materials) + ")");
    }
    Prefixed(path, [&]() { Validate(b.spec); });
    if (b.spec.shape.kind == BeamShape::Kind::kArc) {
      // The arc's length and centre, when given, must be those of its radius, angle and normal.
      const BeamShape& a = b.spec.shape;
      const double length = a.radius * a.angle;
      if (b.has_length && !(std::abs(b.spec.length - length) <= kArcConsistency * length)) {
        Fail(path + ".length", FormatNumber(b.spec.length) + " m: an arc's length is shape.radius x shape.angle = " +
                                   FormatNumber(length) + " m (leave it out)");
      }
      const Vec3 centre = b.spec.start + a.radius * a.normal.normalized().cross(b.spec.axis.normalized());
      if (b.has_center && !((b.center - centre).norm() <= kArcConsistency * a.radius)) {
        Fail(path + ".shape.center",
             FormatVector(b.center) + " m: must be start + radius (normal x axis) = " + FormatVector(centre) + " m");
      }
    }
  }
  // Joints: known kinds, unique names, nodes that exist.
  names.clear();
  for (std::size_t i = 0; i < f.joints.size(); ++i) {
    const JointEntry& jt = f.joints[i];
    const std::string path = Item("joints", i);
    if (FindKind(JointKinds(), jt.kind) == nullptr) {
      Fail(path + ".type", "'" + jt.kind + "', expected one of: " + JoinNames(KindNames(JointKinds())));
    }
    if (!jt.name.empty() && !names.insert(jt.name).second) Fail(path + ".name", "'" + jt.name + "' is used twice");
    if (jt.node.is_ground()) Fail(path + ".node", "'ground' is not allowed here, expected a body node");
    CheckNodeRef(f, jt.node, path + ".node");
    CheckNodeRef(f, jt.other, path + ".to");
  }
  // Loads: known kinds on existing nodes; a rotational spring on a revolute joint.
  for (std::size_t i = 0; i < f.loads.size(); ++i) {
    const LoadEntry& l = f.loads[i];
    const std::string path = Item("loads", i);
    const LoadKind* kind = FindKind(LoadKinds(), l.kind);
    if (kind == nullptr) {
      Fail(path + ".type", "'" + l.kind + "', expected one of: " + JoinNames(KindNames(LoadKinds())));
    }
    if (kind->on_node) CheckNodeRef(f, l.node, path + ".node");
    if (kind->has_to) CheckNodeRef(f, l.other, path + ".to");
    if (l.kind == "distributed-force") {
      const BodyEntry* body = FindBody(f, l.body);
      if (body == nullptr || body->type != BodyType::kBeam) {
        std::vector<std::string_view> beams;
        for (const BodyEntry& b : f.bodies) {
          if (b.type == BodyType::kBeam) beams.push_back(b.name());
        }
        Fail(path + ".body", "'" + l.body + "': no beam of that name (beams: " + JoinNames(beams) + ")");
      }
    }
    if (l.kind == "rotational-spring-damper") {
      const JointEntry* joint = FindJoint(f, l.joint);
      if (joint == nullptr)
        Fail(path + ".joint", "'" + l.joint + "': no joint of that name (give the joint a \"name\")");
      if (joint->kind != "revolute") {
        Fail(path + ".joint", "'" + l.joint + "' is a " + joint->kind + " joint, expected a revolute joint");
      }
    }
  }
  // The analysis' settings.
  Prefixed("analysis", [&]() { Validate(f.analysis); });
  // Probes: known kinds, existing nodes and joints, velocities only in dynamics, unique names.
  std::set<std::string> probe_names;
  for (std::size_t i = 0; i < f.outputs.probes.size(); ++i) {
    const ProbeEntry& p = f.outputs.probes[i];
    const std::string path = Item("outputs.probes", i);
    const ProbeKind* kind = FindKind(ProbeKinds(), p.kind);
    if (kind == nullptr)
      Fail(path + ".type", "'" + p.kind + "', expected one of: " + JoinNames(KindNames(ProbeKinds())));
    if (kind->target == ProbeKind::Target::kJoint) {
      const JointEntry* joint = FindJoint(f, p.joint);
      if (joint == nullptr)
        Fail(path + ".joint", "'" + p.joint + "': no joint of that name (give the joint a \"name\")");
      if (p.kind == "angle" && joint->kind != "revolute") {
        Fail(path + ".joint",
             "'" + p.joint + "' is a " + joint->kind + " joint, an angle probe needs a revolute joint");
      }
      if (p.kind == "driver" && !joint->driven) {
        Fail(path + ".joint", "'" + p.joint + "' has no drive (give it an \"angle\" or a \"distance\")");
      }
    }
    if (kind->target == ProbeKind::Target::kNode) CheckNodeRef(f, p.node, path + ".node");
    if (kind->dynamic_only && f.analysis.type != AnalysisType::kDynamic) {
      Fail(path + ".type", "'" + p.kind + "' needs a dynamic analysis");
    }
    const std::string name = ProbeName(p, static_cast<int>(i));
    if (!probe_names.insert(name).second) Fail(path + ".name", "'" + name + "' is used twice");
    // The name heads CSV columns: no separator, quote or control character in it.
    const bool plain = std::none_of(name.begin(), name.end(), [](char c) {
      return c == ',' || c == '"' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
    });
    if (!plain) {
      std::string shown;
      for (char c : name) shown += static_cast<unsigned char>(c) < 0x20 ? std::string("?") : std::string(1, c);
      Fail(path + ".name", "'" + shown +
                               "': a CSV column name, it must not contain a comma, a quote or a control "
                               "character (give the probe a \"name\")");
    }
  }
}

}  // namespace ancf
