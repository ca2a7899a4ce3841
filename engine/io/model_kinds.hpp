// The kinds a model file can name, each registered once with everything the reader, the writer,
// the builder and the probe output need of it: time functions, joints, loads, probes and
// analyses. A new kind is one entry in its table (model_kinds.cpp) plus its engine class.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "constraints/joints.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/io/json_reader.hpp"
#include "engine/io/model_file.hpp"

namespace ancf {

// ---- Time functions ({"type": ..., ...}) ----
struct TimeFunctionKind {
  std::string_view name;
  TimeFunction::Kind kind;
  std::vector<std::string_view> keys;  // beyond "type"
  TimeFunction (*read)(const json_io::ObjectReader& r);
  void (*write)(const TimeFunction& f, json_io::ojson& j);
};
const std::vector<TimeFunctionKind>& TimeFunctionKinds();
// The time function at key of parent (constant when absent), validated; and its JSON.
TimeFunction ReadTimeFunction(const json_io::ObjectReader& parent, std::string_view key);
json_io::ojson WriteTimeFunction(const TimeFunction& f);

// ---- Joints ----
// What a joint's or force element's builder knows: the built bodies and the global nodes of
// node and to, as joint sides (JointSide: the node and its reference coordinates).
struct JointContext {
  const Model& model;
  int node;   // global node of JointEntry::node
  int other;  // global node of JointEntry::other, -1 for ground
  std::string node_name, other_name;
  JointSide Node() const;
  JointSide Other() const;
};
// What "to" may name: the ground only, a second body only, or either.
enum class Partner { kGround, kBody, kAny };
struct JointKind {
  std::string_view name;
  std::vector<std::string_view> keys;  // beyond type, name, node, to
  Partner partner;
  std::string_view ground_kind;  // kBody: the kind to suggest for the ground
  void (*read)(const json_io::ObjectReader& r, JointEntry& e);
  void (*write)(const JointEntry& e, json_io::ojson& j);
  std::unique_ptr<Constraint> (*build)(const JointEntry& e, const JointContext& c);
};
const std::vector<JointKind>& JointKinds();

// ---- Loads and force elements ----
// A load's builder: the joint context of its node and to, and the joint a rotational spring
// acts on (nullptr otherwise).
struct LoadContext {
  JointContext sides;
  const JointEntry* joint;
};
struct LoadKind {
  std::string_view name;
  std::vector<std::string_view> keys;  // beyond type (node and to included where they apply)
  bool on_node;                        // needs a node
  bool has_to;                         // may name a second side ("to", default ground)
  void (*read)(const json_io::ObjectReader& r, LoadEntry& e);
  void (*write)(const LoadEntry& e, json_io::ojson& j);
  void (*build)(const LoadEntry& e, const LoadContext& c, Model& model);
};
const std::vector<LoadKind>& LoadKinds();

// ---- Probes ----
// The configuration a probe reads: time or load factor, coordinates, velocities (dynamics
// only), multipliers, the instant of the loads, the kinetic energy [J].
struct ProbeSnapshot {
  double t = 0.0;
  const Eigen::VectorXd* q = nullptr;
  const Eigen::VectorXd* v = nullptr;
  const Eigen::VectorXd* lambda = nullptr;
  Instant at;
  double kinetic = 0.0;
};
// A probe resolved in a built model, with its assembly.
struct ProbeContext {
  const BuiltModel& built;
  const Assembly& assembly;
  int probe;  // index in the model file's outputs.probes
};
struct ProbeKind {
  std::string_view name;
  enum class Target { kNone, kNode, kJoint } target;
  bool dynamic_only;  // reads velocities
  // Column suffixes ("x", "y", "z"; the energies; the multipliers' equation indices).
  std::vector<std::string> (*suffixes)(const ProbeContext& c);
  std::vector<double> (*values)(const ProbeContext& c, const ProbeSnapshot& s);
};
const std::vector<ProbeKind>& ProbeKinds();

// ---- Analyses ----
struct AnalysisKind {
  std::string_view name;
  AnalysisType type;
  Analysis (*read)(const json_io::json& j, const std::string& path);
  void (*write)(const Analysis& a, json_io::ojson& j);
};
const std::vector<AnalysisKind>& AnalysisKinds();

// The entry named name in a table (nullptr if none), and the table's names in order.
template <class Kind>
const Kind* FindKind(const std::vector<Kind>& kinds, std::string_view name) {
  for (const Kind& k : kinds) {
    if (k.name == name) return &k;
  }
  return nullptr;
}
template <class Kind>
std::vector<std::string_view> KindNames(const std::vector<Kind>& kinds) {
  std::vector<std::string_view> names;
  for (const Kind& k : kinds) names.push_back(k.name);
  return names;
}

// The CSV columns of probe p ("<name>_<suffix>") and its values at a snapshot.
std::vector<std::string> ProbeColumns(const ModelFile& file, const ProbeContext& c);
std::vector<double> ProbeValues(const ModelFile& file, const ProbeContext& c, const ProbeSnapshot& s);

}  // namespace ancf
