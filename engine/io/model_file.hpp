// Model files (docs/model-format.md): a JSON description of a multibody system (materials,
// tapered-beam bodies, joints and supports, loads, one analysis, outputs). This header is the
// description as data and the four jobs on it, each in its own file: reading with strict checks
// (model_reader.cpp), writing (model_writer.cpp), building an ancf::Model (model_builder.cpp),
// and the kinds of joints, loads, probes and analyses, each registered once
// (model_kinds.hpp). Every error is a std::invalid_argument whose message starts with the JSON
// path of the offending value ("bodies[1].section.a1: a1 = -0.01 m: must be > 0 ...").
#pragma once

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/analysis/analysis.hpp"
#include "engine/assembly/constraint_rank.hpp"
#include "engine/model/model.hpp"

namespace ancf {

// Format version written to the "version" key; versions 1 (beams on ground supports) and 2
// (multibody: rigid bodies, joints between bodies, force elements, initial velocities) are read.
inline constexpr int kModelFileVersion = 2;

// A node addressed as "beam:INDEX", "beam:start", "beam:end" (a beam's nodes), "body" (a rigid
// body's one node), or "ground".
struct NodeRef {
  enum class Where { kGround, kIndex, kStart, kEnd, kBody };
  Where where = Where::kGround;
  std::string body;  // body name (not for ground)
  int index = 0;     // node index within the body, 0 = start (kIndex only)

  static NodeRef Ground() { return {}; }
  static NodeRef Start(std::string body) { return {Where::kStart, std::move(body), 0}; }
  static NodeRef End(std::string body) { return {Where::kEnd, std::move(body), 0}; }
  static NodeRef Index(std::string body, int index) { return {Where::kIndex, std::move(body), index}; }
  static NodeRef Body(std::string body) { return {Where::kBody, std::move(body), 0}; }
  bool is_ground() const { return where == Where::kGround; }
  // The text form above.
  std::string ToString() const;
};

// Parse the text form of a NodeRef; path names the value in messages.
NodeRef ParseNodeRef(const std::string& text, const std::string& path);

struct MaterialEntry {
  std::string name;
  Material material;
};

enum class BodyType { kBeam, kRigid };

// A tapered beam (spec.material is ignored: the material is the entry named material) or a rigid
// body, with its initial velocity: the rigid field v + w x (r - r_ref) about the beam's start or
// the body's centre of mass.
struct BodyEntry {
  BodyType type = BodyType::kBeam;
  TaperedBeamSpec spec;                  // beam; spec.name is the body name of either type
  std::string material;                  // beam
  RigidBodySpec rigid;                   // rigid (rigid.name == spec.name)
  Vec3 velocity = Vec3::Zero();          // [m/s]
  Vec3 angular_velocity = Vec3::Zero();  // [rad/s]
  bool has_center = false;               // an arc's "center", checked against its geometry
  Vec3 center = Vec3::Zero();            // [m]
  bool has_length = true;                // "length" given (an arc's follows from its shape)
  const std::string& name() const { return spec.name; }
  static BodyEntry Beam(TaperedBeamSpec spec, std::string material);
  static BodyEntry Rigid(RigidBodySpec spec);
};

// One joint or support; kind is a registered joint kind (model_kinds.hpp), which decides the
// fields that apply:
//   clamp, torsion-lock         node (to ground)
//   roller                      node, fixed components, point (default: the node's reference position)
//   spherical, fixed            node, to (a body or ground), point (default as roller)
//   revolute, cylindrical,      node, to, point, axis; revolute: angle (a drive), prismatic:
//   prismatic                   distance (a drive)
//   universal                   node, to, point, axis (on node), axis2 (on to)
//   distance                    node, to, point (on to), length (default: the reference distance)
//   node-spherical, weld        node, other (a second node, not ground)
//   prescribed                  node, component, value (default: reference), amplitude, function
struct JointEntry {
  std::string kind;
  std::string name;  // optional, unique; used by joint probes and rotational springs
  NodeRef node;
  NodeRef other;  // "to"
  bool has_point = false;
  Vec3 point = Vec3::Zero();                       // [m]
  std::array<bool, 3> fixed{false, false, false};  // roller: x, y, z fixed
  Vec3 axis = Vec3::UnitZ();                       // [-], nonzero
  Vec3 axis2 = Vec3::UnitX();                      // universal [-]
  double length = -1.0;                            // distance [m]; < 0: the reference distance
  bool driven = false;                             // revolute angle / prismatic distance given
  TimeFunction drive;                              // its theta(t) [rad] or s(t) [m]
  int component = 0;                               // prescribed: 0..11 in [r, r_x, r_y, r_z] order
  bool has_value = false;
  double value = 0.0;      // prescribed q0 [m or -]
  double amplitude = 0.0;  // prescribed A [m or -]
  TimeFunction function;   // prescribed f(t)
};

// One load or force element; kind is a registered load kind: gravity (value g [m/s^2]), force
// (node, value [N]), moment (node, value [N m]), each scaled by its time function; point-mass
// (node, mass [kg]); spring-damper (node, to, point, point2, stiffness, damping, length);
// rotational-spring-damper (joint, stiffness, damping); torque (node, to, axis, torque [N m],
// function); distributed-force (body, force [N/m], range [m], follower, function).
struct LoadEntry {
  std::string kind = "gravity";
  NodeRef node;
  NodeRef other;  // "to" (ground by default)
  Vec3 value = Vec3::Zero();
  TimeFunction function;
  double mass = 0.0;  // [kg]
  bool has_point = false, has_point2 = false;
  Vec3 point = Vec3::Zero(), point2 = Vec3::Zero();  // [m]
  double stiffness = 0.0, damping = 0.0;             // [N/m, N s/m] or [N m/rad, N m s/rad]
  double length = -1.0;                              // [m]; < 0: the reference distance
  std::string joint;                                 // rotational-spring-damper: a revolute's name
  Vec3 axis = Vec3::UnitZ();                         // torque [-]
  double torque = 0.0;                               // [N m]
  std::string body;                                  // distributed-force: a beam's name
  double s0 = 0.0, s1 = -1.0;                        // its arc-length range [m] (s1 < 0: the end)
  bool follower = false;                             // distributed-force: in the section's gradients
  // A gravity, force or moment load.
  static LoadEntry Vector(std::string kind, NodeRef node, Vec3 value, TimeFunction function = {});
};

// One output probe; kind is a registered probe kind (position, displacement, rotation,
// velocity: of a node or rigid body; reaction, multipliers, angle, driver: of a named joint;
// energy).
struct ProbeEntry {
  std::string kind = "position";
  std::string name;   // column prefix; default derived from kind and target
  NodeRef node;       // node probes
  std::string joint;  // reaction: the joint's name
};

struct OutputEntry {
  std::string summary = "summary.json";  // JSON summary, relative to the output folder
  std::string csv = "probes.csv";        // CSV of the probes (written when there are probes)
  std::string vtk;                       // ParaView folder relative to the output folder ("" = none)
  std::string hdf5;                      // HDF5 trajectory relative to the output folder ("" = none)
  std::string checkpoint;                // dynamic: checkpoint file relative to the output folder ("" = none)
  std::vector<ProbeEntry> probes;
};

struct ModelFile {
  int version = kModelFileVersion;
  std::string title;
  std::vector<MaterialEntry> materials;
  std::vector<BodyEntry> bodies;
  std::vector<JointEntry> joints;
  std::vector<LoadEntry> loads;
  Analysis analysis;
  OutputEntry outputs;
};

// Probe name as used for CSV columns and summary keys (its name, or one derived from it).
std::string ProbeName(const ProbeEntry& probe, int index);

// Read and check a model description. Throws std::invalid_argument "<path>: <problem>".
ModelFile ReadModelFile(const nlohmann::json& json);
// Parse text (a whole file) then ReadModelFile; malformed JSON is a std::invalid_argument.
ModelFile ReadModelFileText(const std::string& text);
// Read the file at path (a std::invalid_argument when it cannot be read).
ModelFile LoadModelFile(const std::string& path);

// Write a description as JSON (keys in the documented order); reading it gives f back.
nlohmann::ordered_json WriteModelFile(const ModelFile& file);
// Write it to path (pretty-printed) as one whole file (engine/io/output_file.hpp: "-" stdout, a
// regular file via a temporary renamed into place, a device written through); throws
// OutputError naming option and path when it cannot be written.
void SaveModelFile(const ModelFile& file, const std::string& path, const std::string& option = "--dump-model");

// Checks that need the whole description: names unique and resolvable, node indices in range,
// probes valid for the analysis, the analysis' settings in range. Throws as ReadModelFile.
void ValidateModelFile(const ModelFile& file);

// A joint as built: its constraint, its sides' global nodes (other: -1 for ground), its point
// [m] and axis at the reference.
struct BuiltJoint {
  std::string kind;
  bool driven = false;
  int constraint = -1;
  int node = -1, other = -1;
  Vec3 point = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
};

// The model of a description with the global node of every NodeRef resolved, and the initial
// velocities of its bodies (zero where none is given).
struct BuiltModel {
  Model model;
  std::vector<BuiltJoint> joints;            // one per joint
  std::vector<int> joint_constraint;         // constraint index of each joint
  std::vector<int> probe_node;               // global node of each node probe (-1 otherwise)
  std::vector<int> probe_joint;              // joint index of each joint probe (-1 otherwise)
  Eigen::VectorXd v0;                        // initial velocities [m/s, 1/s]
  bool moving = false;                       // some body has a nonzero initial velocity
  std::vector<RedundantEquation> redundant;  // equations removed (analysis.redundant = remove)
};

// Validate the description, then build the model (bodies, joints and loads in file order) and
// validate it (Model::Validate); then, at the configuration where the analysis starts (the
// reference, at t0 or at the static load time), remove the redundant constraint equations
// (analysis.redundant = remove) or reject them (error). Throws std::invalid_argument naming the
// JSON path, or the constraint.
BuiltModel BuildModel(const ModelFile& file);

// Global node of ref in model (the description's bodies must be those of the model); path names
// the reference in messages.
int ResolveNode(const Model& model, const NodeRef& ref, const std::string& path);

}  // namespace ancf
