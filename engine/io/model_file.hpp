// Model files (docs/model-format.md): a JSON description of a multibody system (materials,
// tapered-beam bodies, joints and supports, loads, one analysis, outputs), read with strict
// validation, built into an ancf::Model plus the analysis settings, and written back. Every
// error is a std::invalid_argument whose message starts with the JSON path of the offending
// value ("bodies[1].section.a1: -0.01 m, must be > 0").
#pragma once

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/dynamics/generalized_alpha.hpp"
#include "engine/dynamics/ida_integrator.hpp"
#include "engine/modal/modal.hpp"
#include "engine/model/model.hpp"
#include "engine/statics/statics.hpp"

namespace ancf {

// Format version written to and accepted from the "version" key.
inline constexpr int kModelFileVersion = 1;

// A node addressed as "body:INDEX", "body:start", "body:end", or "ground".
struct NodeRef {
  enum class Where { kGround, kIndex, kStart, kEnd };
  Where where = Where::kGround;
  std::string body;  // body name (not for ground)
  int index = 0;     // node index within the body, 0 = start (kIndex only)

  static NodeRef Ground() { return {}; }
  static NodeRef Start(std::string body) { return {Where::kStart, std::move(body), 0}; }
  static NodeRef End(std::string body) { return {Where::kEnd, std::move(body), 0}; }
  static NodeRef Index(std::string body, int index) { return {Where::kIndex, std::move(body), index}; }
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

// A tapered beam; spec.material is ignored: the material is the entry named material.
struct BodyEntry {
  TaperedBeamSpec spec;  // spec.name is the body name
  std::string material;
};

// One joint or support; the kind is a Constraint::kind() name. Which fields apply:
//   clamp, torsion-lock         node (to ground)
//   spherical                   node, point (default: the node's reference position)
//   roller                      node, fixed components, point (default as spherical)
//   revolute                    node, axis, point (default as spherical)
//   node-spherical, weld        node, other (a second node, not ground)
//   prescribed                  node, component, value (default: reference), amplitude, function
struct JointEntry {
  std::string kind;
  std::string name;  // optional, unique; used by reaction probes
  NodeRef node;
  NodeRef other;                              // node-spherical, weld
  bool has_point = false;
  Vec3 point = Vec3::Zero();                  // [m]
  std::array<bool, 3> fixed{false, false, false};  // roller: x, y, z fixed
  Vec3 axis = Vec3::UnitZ();                  // revolute [-], nonzero
  int component = 0;                          // prescribed: 0..11 in [r, r_x, r_y, r_z] order
  bool has_value = false;
  double value = 0.0;                         // prescribed q0 [m or -]
  double amplitude = 0.0;                     // prescribed A [m or -]
  TimeFunction function;                      // prescribed f(t)
};

struct LoadEntry {
  enum class Type { kGravity, kForce, kMoment };
  Type type = Type::kGravity;
  NodeRef node;               // force, moment
  Vec3 value = Vec3::Zero();  // g [m/s^2], force [N] or moment [N m]
  TimeFunction function;
};

struct AnalysisEntry {
  enum class Type { kStatic, kDynamic, kModal };
  Type type = Type::kStatic;
  StaticSettings statics;  // static, and the prestress of a prestressed modal analysis
  // dynamic: "ida", "generalized-alpha", "newmark" or "hht" (alpha.scheme follows it).
  std::string integrator = "ida";
  DynamicSettings dynamic;
  IdaSettings ida;
  GeneralizedAlphaSettings alpha;
  ModalSettings modal;
  bool prestress = false;  // modal about the static equilibrium under the loads (settings: statics)
};

struct ProbeEntry {
  enum class Type { kPosition, kDisplacement, kRotation, kVelocity, kReaction, kEnergy };
  Type type = Type::kPosition;
  std::string name;   // column prefix; default derived from type and target
  NodeRef node;       // position, displacement, rotation, velocity
  std::string joint;  // reaction: the joint's name
};

struct OutputEntry {
  std::string summary = "summary.json";  // JSON summary, relative to the output folder
  std::string csv = "probes.csv";        // CSV of the probes (written when there are probes)
  std::string vtk;                       // ParaView folder relative to the output folder ("" = none)
  std::vector<ProbeEntry> probes;
};

struct ModelFile {
  std::string title;
  std::vector<MaterialEntry> materials;
  std::vector<BodyEntry> bodies;
  std::vector<JointEntry> joints;
  std::vector<LoadEntry> loads;
  AnalysisEntry analysis;
  OutputEntry outputs;
};

// Probe name as used for CSV columns and summary keys (its name, or one derived from it).
std::string ProbeName(const ProbeEntry& probe, int index);
// "position", "displacement", ... as in the file.
std::string ToString(ProbeEntry::Type type);

// Read and check a model description. Throws std::invalid_argument "<path>: <problem>".
ModelFile ReadModelFile(const nlohmann::json& json);
// Parse text (a whole file) then ReadModelFile; malformed JSON is a std::invalid_argument.
ModelFile ReadModelFileText(const std::string& text);
// Read the file at path (a std::invalid_argument when it cannot be read).
ModelFile LoadModelFile(const std::string& path);

// Write a description as JSON (keys in the documented order); reading it gives f back.
nlohmann::ordered_json WriteModelFile(const ModelFile& file);
// Write it to path (pretty-printed); throws std::invalid_argument when it cannot be written.
void SaveModelFile(const ModelFile& file, const std::string& path);

// Checks that need the whole description: names unique and resolvable, node indices in range,
// probes valid for the analysis, settings in range. Throws as ReadModelFile.
void ValidateModelFile(const ModelFile& file);

// The model of a description with the global node of every NodeRef resolved.
struct BuiltModel {
  Model model;
  std::vector<int> joint_constraint;  // constraint index of each joint
  std::vector<int> probe_node;        // global node of each node probe (-1 otherwise)
  std::vector<int> probe_constraint;  // constraint index of each reaction probe (-1 otherwise)
};

// Validate the description, then build the model (bodies, joints and loads in file order) and
// validate it (Model::Validate). Throws std::invalid_argument naming the JSON path.
BuiltModel BuildModel(const ModelFile& file);

// Global node of ref in model (the description's bodies must be those of the model); path names
// the reference in messages.
int ResolveNode(const Model& model, const NodeRef& ref, const std::string& path);

}  // namespace ancf
