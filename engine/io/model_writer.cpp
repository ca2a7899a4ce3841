// Model files, writing: the inverse of the reader (keys in the order of docs/model-format.md),
// each kind through its registry entry (model_kinds.hpp).
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "engine/io/json_reader.hpp"
#include "engine/io/model_file.hpp"
#include "engine/io/model_kinds.hpp"
#include "engine/io/output_file.hpp"

namespace ancf {

using json_io::ojson;
using json_io::Values;

nlohmann::ordered_json WriteModelFile(const ModelFile& f) {
  ojson j;
  j["version"] = kModelFileVersion;
  if (!f.title.empty()) j["title"] = f.title;
  j["materials"] = ojson::array();
  for (const MaterialEntry& m : f.materials) {
    j["materials"].push_back({{"name", m.name},
                              {"E", m.material.E},
                              {"nu", m.material.nu},
                              {"rho", m.material.rho},
                              {"damping", m.material.damping}});
  }
  j["bodies"] = ojson::array();
  for (const BodyEntry& b : f.bodies) {
    const TaperedBeamSpec& s = b.spec;
    if (b.type == BodyType::kRigid) {
      const RigidBodySpec& r = b.rigid;
      const Mat3& J = r.inertia;
      j["bodies"].push_back({{"name", r.name},
                             {"type", "rigid"},
                             {"mass", r.mass},
                             {"inertia", {J(0, 0), J(1, 1), J(2, 2), J(0, 1), J(0, 2), J(1, 2)}},
                             {"position", Values(r.position)},
                             {"x_axis", Values(r.x_axis)},
                             {"y_axis", Values(r.y_axis)},
                             {"velocity", Values(b.velocity)},
                             {"angular_velocity", Values(b.angular_velocity)}});
      if (!r.visual_size.isZero(0.0) || !r.visual_center.isZero(0.0)) {
        j["bodies"].back()["visual"] = {
            {"type", "box"}, {"size", Values(r.visual_size)}, {"center", Values(r.visual_center)}};
      }
      continue;
    }
    j["bodies"].push_back(
        {{"name", s.name},
         {"material", b.material},
         {"start", Values(s.start)},
         {"axis", Values(s.axis)},
         {"y_axis", Values(s.y_axis)},
         {"length", s.length},
         {"elements", s.elements},
         {"section", {{"a0", s.section.a0}, {"a1", s.section.a1}, {"b0", s.section.b0}, {"b1", s.section.b1}}},
         {"taper", std::string(ToString(s.taper))},
         {"formulation", std::string(ToString(s.formulation))},
         {"quadrature", {s.quadrature.nx, s.quadrature.ny, s.quadrature.nz}},
         {"velocity", Values(b.velocity)},
         {"angular_velocity", Values(b.angular_velocity)}});
    ojson& jb = j["bodies"].back();
    if (s.shape.kind == BeamShape::Kind::kArc) {
      jb.erase("length");
      jb["shape"] = {
          {"type", "arc"}, {"radius", s.shape.radius}, {"angle", s.shape.angle}, {"normal", Values(s.shape.normal)}};
      if (b.has_center) jb["shape"]["center"] = Values(b.center);
    } else if (s.shape.kind == BeamShape::Kind::kNodes) {
      for (const char* key : {"start", "axis", "length"}) jb.erase(key);
      jb["shape"] = {{"type", "nodes"}};
      const std::pair<const char*, const std::vector<Vec3>*> lists[] = {
          {"positions", &s.shape.positions}, {"tangents", &s.shape.tangents}, {"y_axes", &s.shape.y_axes}};
      for (const auto& [key, list] : lists) {
        if (list->empty()) continue;
        ojson a = ojson::array();
        for (const Vec3& v : *list) a.push_back(Values(v));
        jb["shape"][key] = a;
      }
    }
  }
  j["joints"] = ojson::array();
  for (const JointEntry& e : f.joints) {
    ojson jt = {{"type", e.kind}, {"node", e.node.ToString()}, {"to", e.other.ToString()}};
    if (!e.name.empty()) jt["name"] = e.name;
    if (const JointKind* kind = FindKind(JointKinds(), e.kind)) kind->write(e, jt);
    j["joints"].push_back(jt);
  }
  j["loads"] = ojson::array();
  for (const LoadEntry& l : f.loads) {
    const LoadKind* kind = FindKind(LoadKinds(), l.kind);
    ojson jl = {{"type", l.kind}};
    if (kind && kind->on_node) jl["node"] = l.node.ToString();
    if (kind && kind->has_to) jl["to"] = l.other.ToString();
    if (kind) kind->write(l, jl);
    j["loads"].push_back(jl);
  }
  // Analysis: the settings of its type only; NaN (derived) and infinite (no limit) are omitted.
  ojson ja = {{"type", std::string(ToString(f.analysis.type))}};
  for (const AnalysisKind& kind : AnalysisKinds()) {
    if (kind.type == f.analysis.type) kind.write(f.analysis, ja);
  }
  j["analysis"] = ja;
  ojson jo = {{"summary", f.outputs.summary}, {"csv", f.outputs.csv}, {"probes", ojson::array()}};
  if (!f.outputs.vtk.empty()) jo["vtk"] = f.outputs.vtk;
  if (!f.outputs.hdf5.empty()) jo["hdf5"] = f.outputs.hdf5;
  if (!f.outputs.checkpoint.empty()) jo["checkpoint"] = f.outputs.checkpoint;
  for (const ProbeEntry& p : f.outputs.probes) {
    ojson jp = {{"type", p.kind}};
    if (!p.name.empty()) jp["name"] = p.name;
    const ProbeKind* kind = FindKind(ProbeKinds(), p.kind);
    if (kind && kind->target == ProbeKind::Target::kJoint) jp["joint"] = p.joint;
    if (kind && kind->target == ProbeKind::Target::kNode) jp["node"] = p.node.ToString();
    jo["probes"].push_back(jp);
  }
  j["outputs"] = jo;
  return j;
}

void SaveModelFile(const ModelFile& file, const std::string& path, const std::string& option) {
  WriteOutput(path, WriteModelFile(file).dump(2) + "\n", option);
}

}  // namespace ancf
