// Model files: write -> read round trip (the same model: node coordinates, elements, constraint
// kinds and coordinates, loads), and bad input rejected with a message naming the JSON path, the
// value and what is expected.
#include "engine/io/model_file.hpp"
#include "engine/io/json_reader.hpp"

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "test/support/model_file_errors.hpp"

namespace ancf {
namespace {

using nlohmann::json;

// Every joint kind and every load type on two bodies, with a dynamic analysis and all probes.
ModelFile EverythingFile() {
  ModelFile f;
  f.title = "round trip";
  Material steel;
  steel.damping = 1e-4;
  f.materials.push_back({"steel", steel});
  TaperedBeamSpec a;
  a.name = "a";
  a.elements = 3;
  a.section = {0.01, 0.02, 0.012, 0.025};
  a.taper = Taper::kI;
  a.quadrature = {5, 3, 2};
  TaperedBeamSpec b;
  b.name = "b";
  b.elements = 2;
  b.start = Vec3(1.0, 0.0, 0.0);
  b.axis = Vec3(0.0, 1.0, 0.0);
  b.y_axis = Vec3(-1.0, 0.0, 0.0);
  b.length = 0.5;
  b.formulation = Formulation::kEnhanced;
  f.bodies = {BodyEntry::Beam(a, "steel"), BodyEntry::Beam(b, "steel")};
  JointEntry clamp;
  clamp.kind = "clamp";
  clamp.name = "root";
  clamp.node = NodeRef::Start("a");
  JointEntry spherical;
  spherical.kind = "spherical";
  spherical.node = NodeRef::Index("a", 1);
  spherical.has_point = true;
  spherical.point = Vec3(1.0 / 3.0, 0.0, 0.0);
  JointEntry roller;
  roller.kind = "roller";
  roller.node = NodeRef::End("b");
  roller.fixed = {true, false, true};
  JointEntry lock;
  lock.kind = "torsion-lock";
  lock.node = NodeRef::End("b");
  JointEntry revolute;
  revolute.kind = "revolute";
  revolute.node = NodeRef::Index("b", 1);
  revolute.axis = Vec3(0.0, 1.0, 0.0);
  JointEntry node_spherical;
  node_spherical.kind = "node-spherical";
  node_spherical.node = NodeRef::End("a");
  node_spherical.other = NodeRef::Start("b");
  JointEntry weld = node_spherical;
  weld.kind = "weld";
  weld.name = "joint";
  JointEntry prescribed;
  prescribed.kind = "prescribed";
  prescribed.node = NodeRef::Index("a", 2);
  prescribed.component = 1;
  prescribed.amplitude = 1e-3;
  prescribed.function = TimeFunction::Ramp(0.1, 0.3);
  f.joints = {clamp, spherical, roller, lock, revolute, node_spherical, weld, prescribed};
  f.loads = {LoadEntry::Vector("gravity", NodeRef::Ground(), Vec3(0.0, -9.81, 0.0)),
             LoadEntry::Vector("force", NodeRef::End("b"), Vec3(1.0, 2.0, 3.0), TimeFunction::Ramp(0.0, 0.5)),
             LoadEntry::Vector("moment", NodeRef::Index("b", 1), Vec3(0.0, 0.0, 4.5))};
  f.analysis.type = AnalysisType::kDynamic;
  f.analysis.integrator = Integrator::kHht;
  f.analysis.alpha.scheme = AlphaScheme::kHht;
  f.analysis.alpha.alpha = -0.2;
  f.analysis.dynamic.t_end = 0.25;
  f.analysis.dynamic.output_dt = 0.05;
  f.outputs.summary = "s.json";
  f.outputs.hdf5 = "t.h5";
  f.outputs.probes = {{"position", "", NodeRef::End("b"), ""},     {"displacement", "d", NodeRef::Index("a", 2), ""},
                      {"rotation", "", NodeRef::End("a"), ""},     {"velocity", "v", NodeRef::End("b"), ""},
                      {"reaction", "", NodeRef::Ground(), "root"}, {"energy", "", NodeRef::Ground(), ""}};
  return f;
}

TEST(ModelFile, WriteThenReadGivesTheSameModel) {
  const ModelFile original = EverythingFile();
  const nlohmann::ordered_json written = WriteModelFile(original);
  const ModelFile read = ReadModelFileText(written.dump(2));
  // The JSON of the read description is the JSON written.
  EXPECT_EQ(WriteModelFile(read), written);
  const BuiltModel x = BuildModel(original), y = BuildModel(read);
  ASSERT_EQ(x.model.num_nodes(), y.model.num_nodes());
  EXPECT_EQ(x.model.num_nodes(), 4 + 3);
  EXPECT_EQ(x.model.reference(), y.model.reference());
  ASSERT_EQ(x.model.elements().size(), y.model.elements().size());
  EXPECT_EQ(x.model.elements().size(), 5u);
  for (std::size_t e = 0; e < x.model.elements().size(); ++e) {
    EXPECT_EQ(x.model.elements()[e].nodes, y.model.elements()[e].nodes);
    EXPECT_EQ(x.model.elements()[e].element.taper(), y.model.elements()[e].element.taper());
    EXPECT_EQ(x.model.elements()[e].element.formulation(), y.model.elements()[e].element.formulation());
  }
  ASSERT_EQ(x.model.constraints().size(), 8u);
  ASSERT_EQ(y.model.constraints().size(), 8u);
  const std::vector<std::string> kinds = {"clamp",    "spherical",      "roller", "torsion-lock",
                                          "revolute", "node-spherical", "weld",   "prescribed"};
  for (std::size_t c = 0; c < 8; ++c) {
    EXPECT_EQ(x.model.constraints()[c]->kind(), kinds[c]);
    EXPECT_EQ(y.model.constraints()[c]->kind(), kinds[c]);
    EXPECT_EQ(x.model.constraints()[c]->dofs(), y.model.constraints()[c]->dofs());
    EXPECT_EQ(x.model.constraints()[c]->size(), y.model.constraints()[c]->size());
  }
  ASSERT_EQ(y.model.gravity().size(), 1u);
  EXPECT_EQ(y.model.gravity()[0].g, Vec3(0.0, -9.81, 0.0));
  ASSERT_EQ(y.model.forces().size(), 1u);
  EXPECT_EQ(y.model.forces()[0].node, x.model.forces()[0].node);
  EXPECT_EQ(y.model.forces()[0].force, Vec3(1.0, 2.0, 3.0));
  EXPECT_EQ(y.model.forces()[0].f.kind, TimeFunction::Kind::kRamp);
  EXPECT_EQ(y.model.forces()[0].f.t1, 0.5);
  ASSERT_EQ(y.model.moments().size(), 1u);
  EXPECT_EQ(y.model.moments()[0].node, 4 + 1);
  EXPECT_EQ(y.model.moments()[0].moment, Vec3(0.0, 0.0, 4.5));
  EXPECT_EQ(y.model.bodies()[0].spec.material.damping, 1e-4);
  EXPECT_EQ(read.analysis.alpha.scheme, AlphaScheme::kHht);
  EXPECT_EQ(read.analysis.alpha.alpha, -0.2);
  EXPECT_EQ(y.probe_node, x.probe_node);
  EXPECT_EQ(y.probe_joint, x.probe_joint);
}

TEST(ModelFile, EveryAnalysisTypeRoundTrips) {
  ModelFile f = EverythingFile();
  f.outputs.probes.erase(f.outputs.probes.begin() + 3);  // velocity: dynamics only
  f.analysis = Analysis{};
  f.analysis.type = AnalysisType::kStatic;
  f.analysis.statics.load_steps = 7;
  EXPECT_EQ(WriteModelFile(ReadModelFile(WriteModelFile(f))), WriteModelFile(f));
  f.analysis.type = AnalysisType::kModal;
  f.analysis.prestress = true;
  f.analysis.modal.modes = 5;
  f.analysis.modal.solver = ModalSettings::Solver::kDense;
  const ModelFile modal = ReadModelFile(WriteModelFile(f));
  EXPECT_TRUE(modal.analysis.prestress);
  EXPECT_EQ(modal.analysis.statics.load_steps, 7);
  EXPECT_EQ(modal.analysis.modal.modes, 5);
  f = EverythingFile();
  f.analysis.integrator = Integrator::kIda;
  f.analysis.ida.atol = 1e-9;
  f.analysis.ida.linear_solver = IdaSettings::LinearSolver::kKlu;
  const ModelFile ida = ReadModelFile(WriteModelFile(f));
  EXPECT_EQ(ida.analysis.ida.atol, 1e-9);
  EXPECT_EQ(ida.analysis.ida.linear_solver, IdaSettings::LinearSolver::kKlu);
  EXPECT_TRUE(std::isnan(ida.analysis.ida.atol_position));
  f = EverythingFile();
  f.analysis.integrator = Integrator::kHht;
  f.analysis.alpha.newton = NewtonUpdate::kReuse;
  EXPECT_EQ(ReadModelFile(WriteModelFile(f)).analysis.alpha.newton, NewtonUpdate::kReuse);
}

// A small valid file that each bad case edits.
const char* const kBase = R"({
  "version": 1,
  "materials": [{"name": "steel", "E": 2.1e11, "nu": 0.3, "rho": 7850}],
  "bodies": [{"name": "beam", "material": "steel", "length": 1, "elements": 2,
              "section": {"a0": 0.01, "a1": 0.03, "b0": 0.01, "b1": 0.03}}],
  "joints": [{"type": "clamp", "name": "root", "node": "beam:start"}],
  "loads": [{"type": "force", "node": "beam:end", "force": [0, -10, 0]}],
  "analysis": {"type": "static"},
  "outputs": {"probes": [{"type": "position", "node": "beam:end"}]}
})";

// The message of the std::invalid_argument that reading and building text throws ("" if none).
std::string ErrorOf(const std::string& text) { return test::ModelFileErrorOf(text); }

TEST(ModelFile, BaseFileIsValid) {
  EXPECT_EQ(ErrorOf(kBase), "");
  const BuiltModel b = BuildModel(ReadModelFileText(kBase));
  EXPECT_EQ(b.model.num_nodes(), 3);
  EXPECT_EQ(b.probe_node, std::vector<int>{2});
}

struct BadCase {
  const char* what;
  std::function<void(json&)> edit;
  const char* fragment;
};

TEST(ModelFile, BadInputNamesPathValueAndExpectation) {
  const std::vector<BadCase> cases = {
      {"missing key", [](json& j) { j["bodies"][0].erase("length"); },
       "bodies[0]: missing key 'length' (a number [m])"},
      {"unknown key", [](json& j) { j["bodies"][0]["sectoin"] = 1; },
       "bodies[0].sectoin: unknown key (expected one of: name, type, material, start"},
      {"wrong type", [](json& j) { j["bodies"][0]["length"] = "1"; },
       "bodies[0].length: \"1\" is a string, expected a number [m]"},
      {"negative side", [](json& j) { j["bodies"][0]["section"]["a1"] = -0.01; },
       "bodies[0].section.a1: beam 'beam' a1 = -0.01 m: must be > 0"},
      {"unknown taper", [](json& j) { j["bodies"][0]["taper"] = "III"; },
       "bodies[0].taper: 'III', expected one of: I, II, II-consistent"},
      {"unknown integrator",
       [](json& j) {
         j["analysis"] = {{"type", "dynamic"}, {"integrator", "rk4"}, {"t_end", 1}, {"output_dt", 0.1}};
       },
       "analysis.integrator: 'rk4', expected one of: ida, generalized-alpha, newmark, hht"},
      {"unknown joint kind", [](json& j) { j["joints"][0]["type"] = "hinge"; },
       "joints[0].type: 'hinge', expected one of: clamp, spherical, roller"},
      {"node index out of range", [](json& j) { j["joints"][0]["node"] = "beam:9"; },
       "joints[0].node: 'beam:9': node index 9 out of range (body 'beam' has nodes 0..2)"},
      {"unknown body", [](json& j) { j["loads"][0]["node"] = "bem:end"; },
       "loads[0].node: 'bem:end': no body named 'bem' (bodies: beam)"},
      {"bad node syntax", [](json& j) { j["joints"][0]["node"] = "beam:"; },
       "joints[0].node: 'beam:', expected \"BEAM:INDEX\""},
      {"beam named as a rigid body", [](json& j) { j["joints"][0]["node"] = "beam"; },
       "joints[0].node: 'beam': 'beam' is a beam: name one of its nodes as 'beam:INDEX'"},
      {"unknown material", [](json& j) { j["bodies"][0]["material"] = "stel"; },
       "bodies[0].material: 'stel': no material of that name (materials: steel)"},
      {"zero elements", [](json& j) { j["bodies"][0]["elements"] = 0; },
       "bodies[0].elements: beam 'beam' elements = 0: must be in [1, 100000]"},
      {"fractional elements", [](json& j) { j["bodies"][0]["elements"] = 2.5; },
       "bodies[0].elements: 2.5 is a number, expected an integer"},
      {"negative E", [](json& j) { j["materials"][0]["E"] = -1; }, "materials[0].E: E = -1 Pa: must be > 0"},
      {"nu too large", [](json& j) { j["materials"][0]["nu"] = 0.5; },
       "materials[0].nu: nu = 0.5: must be in [0, 0.5)"},
      {"unknown analysis", [](json& j) { j["analysis"]["type"] = "transient"; },
       "analysis.type: 'transient', expected one of: static, dynamic, modal"},
      {"missing analysis", [](json& j) { j.erase("analysis"); }, "(top level): missing key 'analysis'"},
      {"ramp backwards",
       [](json& j) {
         j["loads"][0]["function"] = {{"type", "ramp"}, {"t0", 1}, {"t1", 0}};
       },
       "loads[0].function.t1: t1 = 0 s: must be > t0 = 1 s"},
      {"unknown function kind",
       [](json& j) {
         j["loads"][0]["function"] = {{"type", "sine"}};
       },
       "loads[0].function.type: 'sine', expected one of: constant, ramp, harmonic, smooth-step, table, expression"},
      {"negative frequency",
       [](json& j) {
         j["loads"][0]["function"] = {{"type", "harmonic"}, {"amplitude", 1}, {"frequency", -3}};
       },
       "loads[0].function.frequency: frequency = -3 Hz: must be >= 0"},
      {"table out of order",
       [](json& j) {
         j["loads"][0]["function"] = {{"type", "table"}, {"t", {0, 2, 1}}, {"f", {0, 1, 2}}};
       },
       "loads[0].function.t[2]: t[2] = 1 s"},
      {"table lengths",
       [](json& j) {
         j["loads"][0]["function"] = {{"type", "table"}, {"t", {0, 1, 2}}, {"f", {0, 1}}};
       },
       "loads[0].function.t: table t has 3 times and f 2 values: must be as many"},
      {"expression syntax",
       [](json& j) {
         j["loads"][0]["function"] = {{"type", "expression"}, {"f", "sin(t"}};
       },
       "loads[0].function.f: expression f = 'sin(t': "},
      {"static settings", [](json& j) { j["analysis"]["load_steps"] = 0; },
       "analysis.load_steps: load_steps = 0: must be >= 1"},
      {"ida settings",
       [](json& j) {
         j["analysis"] = {{"type", "dynamic"}, {"integrator", "ida"}, {"t_end", 1}, {"output_dt", 0.1}, {"rtol", 2}};
       },
       "analysis.rtol: rtol = 2: must be in (0, 1)"},
      {"setting of the other integrator",
       [](json& j) {
         j["analysis"] = {{"type", "dynamic"}, {"integrator", "ida"}, {"t_end", 1}, {"output_dt", 0.1}, {"dt", 0.01}};
       },
       "analysis.dt: unknown key (expected one of:"},
      {"ground load", [](json& j) { j["loads"][0]["node"] = "ground"; },
       "loads[0].node: 'ground' is not allowed here, expected a body node"},
      {"weld to ground",
       [](json& j) {
         j["joints"][0] = {{"type", "weld"}, {"node", "beam:0"}, {"to", "ground"}};
       },
       "joints[0].to: 'ground': a weld joint connects two body nodes"},
      {"roller component",
       [](json& j) {
         j["joints"][0] = {{"type", "roller"}, {"node", "beam:0"}, {"fix", {"w"}}};
       },
       "joints[0].fix[0]: 'w', expected \"x\", \"y\" or \"z\""},
      {"velocity in statics", [](json& j) { j["outputs"]["probes"][0]["type"] = "velocity"; },
       "outputs.probes[0].type: 'velocity' needs a dynamic analysis"},
      {"reaction of an unknown joint",
       [](json& j) {
         j["outputs"]["probes"][0] = {{"type", "reaction"}, {"joint", "tip"}};
       },
       "outputs.probes[0].joint: 'tip': no joint of that name"},
      {"parallel y axis",
       [](json& j) {
         j["bodies"][0]["y_axis"] = {2, 0, 0};
       },
       "bodies[0].y_axis: beam 'beam' y_axis = (2,0,0) is parallel to axis = (1,0,0): must not be"},
      {"quadrature",
       [](json& j) {
         j["bodies"][0]["quadrature"] = {7, 2, 2};
       },
       "bodies[0].quadrature[0]: beam 'beam' quadrature nx = 7 points: must be in [1, 6]"},
      {"vector length",
       [](json& j) {
         j["loads"][0]["force"] = {1, 2};
       },
       "loads[0].force: [1,2] is an array, expected an array of 3 numbers [N]"},
      {"version", [](json& j) { j["version"] = 3; }, "version: 3, expected 1 or 2"},
      {"prescribed component",
       [](json& j) {
         j["joints"][0] = {{"type", "prescribed"}, {"node", "beam:1"}, {"component", 12}, {"amplitude", 0}};
       },
       "joints[0].component: prescribed motion component = 12: must be in 0..11"},
      {"universal axes not perpendicular",
       [](json& j) {
         j["joints"][0] = {{"type", "universal"}, {"node", "beam:0"}, {"axis", {1, 1, 0}}, {"axis2", {1, 0, 0}}};
       },
       "joints[0].axis2: universal joint axis2"},
      {"duplicate constraint",
       [](json& j) {
         j["joints"].push_back({{"type", "clamp"}, {"node", "beam:0"}});
       },
       "model: joints[1] (clamp at node 0) duplicates joints[0]"},
  };
  ASSERT_GE(cases.size(), 15u);
  for (const BadCase& c : cases) {
    json j = json::parse(kBase);
    c.edit(j);
    const std::string message = ErrorOf(j.dump());
    EXPECT_NE(message.find(c.fragment), std::string::npos) << c.what << ": got '" << message << "'";
  }
}

TEST(ModelFile, MalformedTextIsRejected) {
  const std::string base = kBase;
  EXPECT_NE(ErrorOf(base.substr(0, base.size() / 2)).find("invalid JSON: "), std::string::npos);
  std::string twice = base;
  twice.replace(twice.find("\"length\": 1,"), 12, "\"length\": 1, \"length\": 2,");
  EXPECT_NE(ErrorOf(twice).find("invalid JSON: duplicate key 'length'"), std::string::npos) << ErrorOf(twice);
  EXPECT_NE(ErrorOf("[1, 2]").find("(top level): [1,2] is an array, expected an object"), std::string::npos);
}

// JSON-path overrides (ancfdae run --set, the Python module's with_overrides): the value at the
// path replaced, a new key allowed only as the last one, and each bad path named.
TEST(ModelOverride, ReplacesTheValueAtThePath) {
  nlohmann::json j = nlohmann::json::parse(R"({"materials": [{"E": 1, "nu": 0}], "analysis": {"t_end": 1}})");
  json_io::ApplyOverride(j, "materials[0].E", 2e8);
  json_io::ApplyOverride(j, "analysis.t_end", 0.5);
  json_io::ApplyOverride(j, "analysis.integrator", "hht");
  EXPECT_EQ(j["materials"][0]["E"], 2e8);
  EXPECT_EQ(j["analysis"]["t_end"], 0.5);
  EXPECT_EQ(j["analysis"]["integrator"], "hht");
  json_io::ApplyOverride(j, "materials[0]", nlohmann::json::parse(R"({"E": 3})"));
  EXPECT_EQ(j["materials"][0], nlohmann::json::parse(R"({"E": 3})"));
}

TEST(ModelOverride, BadPathsAreNamed) {
  const nlohmann::json base = nlohmann::json::parse(R"({"materials": [{"E": 1}], "analysis": {"t_end": 1}})");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"materials[1].E", "materials[1]: no such item (materials has 1)"},
      {"material[0].E", "material: no such key in the model"},
      {"analysis.t_end.x", "analysis.t_end: is not an object, so it has no key 'x'"},
      {"analysis[0]", "analysis: is not an array, so it has no item [0]"},
      {"materials[x].E", "materials[x].E: malformed index after 'materials' (expected [N], N = 0, 1, ...)"},
      {"analysis..t_end", "analysis..t_end: empty key after 'analysis'"},
      {"analysis.", "analysis.: ends with '.'"},
      {"materials[0].", "materials[0].: ends with '.'"},
      {"[0]", "(top level): is not an array, so it has no item [0]"},
      {"", "(empty path): expected a JSON path such as materials[0].E"},
  };
  for (const auto& [path, message] : cases) {
    nlohmann::json j = base;
    try {
      json_io::ApplyOverride(j, path, 1.0);
      ADD_FAILURE() << path << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), message) << path;
    }
  }
}

TEST(ModelOverride, ValuesAreJsonOrAWord) {
  EXPECT_EQ(json_io::ParseOverride("materials[0].E=2e8", "--set").second, 2e8);
  EXPECT_EQ(json_io::ParseOverride("a=[1,2,3]", "--set").second, nlohmann::json::parse("[1,2,3]"));
  EXPECT_EQ(json_io::ParseOverride("a=hht", "--set").second, "hht");
  EXPECT_EQ(json_io::ParseOverride("a=\"x=y\"", "--set"), (std::pair<std::string, nlohmann::json>{"a", "x=y"}));
  EXPECT_THROW(json_io::ParseOverride("=1", "--set"), std::invalid_argument);
  EXPECT_THROW(json_io::ParseOverride("a", "--set"), std::invalid_argument);
}

}  // namespace
}  // namespace ancf
