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
#include "engine/model/model.hpp"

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

// One joint or support; kind is a registered joint kind (model_kinds.hpp), which decides the
// fields that apply:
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
  NodeRef other;  // node-spherical, weld
  bool has_point = false;
  Vec3 point = Vec3::Zero();                       // [m]
  std::array<bool, 3> fixed{false, false, false};  // roller: x, y, z fixed
  Vec3 axis = Vec3::UnitZ();                       // revolute [-], nonzero
  int component = 0;                               // prescribed: 0..11 in [r, r_x, r_y, r_z] order
  bool has_value = false;
  double value = 0.0;      // prescribed q0 [m or -]
  double amplitude = 0.0;  // prescribed A [m or -]
  TimeFunction function;   // prescribed f(t)
};

// One load; kind is a registered load kind: gravity (value g [m/s^2]), force (node, value [N]),
// moment (node, value [N m]), each scaled by its time function.
struct LoadEntry {
  std::string kind = "gravity";
  NodeRef node;
  Vec3 value = Vec3::Zero();
  TimeFunction function;
};

// One output probe; kind is a registered probe kind (position, displacement, rotation,
// velocity: of a node; reaction: of a named joint; energy).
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
  std::vector<ProbeEntry> probes;
};

struct ModelFile {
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
// Write it to path (pretty-printed); throws std::invalid_argument when it cannot be written.
void SaveModelFile(const ModelFile& file, const std::string& path);

// Checks that need the whole description: names unique and resolvable, node indices in range,
// probes valid for the analysis, the analysis' settings in range. Throws as ReadModelFile.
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
