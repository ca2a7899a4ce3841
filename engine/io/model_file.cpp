// Model files: strict JSON reader (every key known, every value typed and range-checked, each
// message prefixed by the JSON path), the writer (the inverse of the reader), and the builder
// of an ancf::Model from a description (format: docs/model-format.md).
#include "engine/io/model_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "constraints/all.hpp"
#include "engine/base/format.hpp"
#include "engine/model/dofs.hpp"
#include "engine/model/kinematics.hpp"

namespace ancf {
namespace {

using nlohmann::json;
// The writer keeps the keys in the order of docs/model-format.md.
using ojson = nlohmann::ordered_json;

// Longest excerpt of an offending value quoted in a message [characters].
constexpr std::size_t kMaxShown = 60;
// Unit vectors are accepted down to this length and normalized [-].
constexpr double kMinDirectionNorm = 1e-12;
// y_axis is rejected when its part perpendicular to axis is shorter than this (relative) [-].
constexpr double kParallelLimit = 1e-6;
// Upper bound on elements per beam (as Model::AddTaperedBeam).
constexpr int kMaxElements = 100000;
// Deepest nesting of arrays and objects accepted in a file (the format needs 4 levels,
// bodies[i].section): far deeper text would overflow the stack wherever a value is printed
// recursively (json::dump of an offending value in a message).
constexpr int kMaxJsonDepth = 64;

const std::vector<std::string_view> kJointKinds = {"clamp",          "spherical", "roller",    "torsion-lock",
                                                   "revolute",       "node-spherical", "weld", "prescribed"};
const std::vector<std::string_view> kIntegrators = {"ida", "generalized-alpha", "newmark", "hht"};

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  std::string message = path;
  message += ": ";
  message += problem;
  throw std::invalid_argument(message);
}

std::string Child(const std::string& path, std::string_view key) {
  std::string out = path;
  if (!out.empty()) out += ".";
  out += key;
  return out;
}

std::string Item(const std::string& path, std::size_t i) {
  std::string out = path;
  out += "[";
  out += std::to_string(i);
  out += "]";
  return out;
}

std::string Join(const std::vector<std::string_view>& names) {
  std::string out;
  for (std::string_view n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

std::string Join(const std::vector<std::string>& names) {
  return Join(std::vector<std::string_view>(names.begin(), names.end()));
}

std::string TypeName(const json& v) {
  switch (v.type()) {
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::null: return "null";
    case json::value_t::number_float: return "a number";
    default: return "an integer";
  }
}

// The offending value as it appears in the file, shortened.
std::string Shown(const json& v) {
  std::string text = v.is_number_float() ? FormatNumber(v.get<double>()) : v.dump();
  if (text.size() > kMaxShown) text = text.substr(0, kMaxShown) + "...";
  return text;
}

[[noreturn]] void FailType(const std::string& path, const json& v, const std::string& expected) {
  std::string problem = Shown(v);
  problem += " is ";
  problem += TypeName(v);
  problem += ", expected ";
  problem += expected;
  Fail(path, problem);
}

std::string WithUnit(double value, std::string_view unit) {
  std::string text = FormatNumber(value);
  if (!unit.empty()) {
    text += " ";
    text += unit;
  }
  return text;
}

// "<value> <unit>, must be <requirement>" at path unless ok.
void Require(bool ok, const std::string& path, double value, std::string_view unit, std::string_view requirement) {
  if (ok) return;
  std::string problem = WithUnit(value, unit);
  problem += ", must be ";
  problem += requirement;
  Fail(path, problem);
}

// Run f; an std::invalid_argument it throws gets "path: " in front.
void Prefixed(const std::string& path, const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    Fail(path, e.what());
  }
}

// An object at a path whose keys must all be among the allowed ones.
class ObjectReader {
 public:
  ObjectReader(const json& j, std::string path, const std::vector<std::string_view>& allowed)
      : j_(j), path_(std::move(path)) {
    if (!j.is_object()) FailType(path_.empty() ? std::string("(top level)") : path_, j, "an object");
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (std::find(allowed.begin(), allowed.end(), it.key()) == allowed.end()) {
        std::string problem = "unknown key (expected one of: ";
        problem += Join(allowed);
        problem += ")";
        Fail(Child(path_, it.key()), problem);
      }
    }
  }

  const std::string& path() const { return path_; }
  std::string Path(std::string_view key) const { return Child(path_, key); }
  bool Has(std::string_view key) const { return j_.contains(key); }

  // The value of a required key.
  const json& Required(std::string_view key, std::string_view what) const {
    auto it = j_.find(key);
    if (it == j_.end()) {
      std::string problem = "missing key '";
      problem += key;
      problem += "' (";
      problem += what;
      problem += ")";
      Fail(path_.empty() ? std::string("(top level)") : path_, problem);
    }
    return *it;
  }

  double Number(std::string_view key, std::string_view unit, std::optional<double> fallback = {}) const {
    std::string expected = "a number";
    if (!unit.empty()) {
      expected += " [";
      expected += unit;
      expected += "]";
    }
    if (!Has(key) && fallback) return *fallback;
    const json& v = Required(key, expected);
    if (!v.is_number()) FailType(Path(key), v, expected);
    return v.get<double>();
  }

  int Integer(std::string_view key, std::optional<int> fallback = {}) const {
    if (!Has(key) && fallback) return *fallback;
    const json& v = Required(key, "an integer");
    if (!v.is_number_integer()) FailType(Path(key), v, "an integer");
    const long long value = v.get<long long>();
    if (value < -2147483647LL || value > 2147483647LL) FailType(Path(key), v, "an integer of at most 9 digits");
    return static_cast<int>(value);
  }

  long Long(std::string_view key, long fallback) const {
    if (!Has(key)) return fallback;
    const json& v = j_.at(key);
    if (!v.is_number_integer()) FailType(Path(key), v, "an integer");
    return v.get<long>();
  }

  bool Boolean(std::string_view key, bool fallback) const {
    if (!Has(key)) return fallback;
    const json& v = j_.at(key);
    if (!v.is_boolean()) FailType(Path(key), v, "true or false");
    return v.get<bool>();
  }

  std::string String(std::string_view key, std::optional<std::string> fallback = {}) const {
    if (!Has(key) && fallback) return *fallback;
    const json& v = Required(key, "a string");
    if (!v.is_string()) FailType(Path(key), v, "a string");
    return v.get<std::string>();
  }

  // A string that must be one of choices.
  std::string Choice(std::string_view key, const std::vector<std::string_view>& choices,
                     std::optional<std::string> fallback = {}) const {
    std::string expected = "one of: ";
    expected += Join(choices);
    if (!Has(key) && fallback) return *fallback;
    const json& v = Required(key, expected);
    if (!v.is_string()) FailType(Path(key), v, expected);
    const std::string s = v.get<std::string>();
    if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
      std::string problem = "'";
      problem += s;
      problem += "', expected ";
      problem += expected;
      Fail(Path(key), problem);
    }
    return s;
  }

  Vec3 Vector(std::string_view key, std::string_view unit, std::optional<Vec3> fallback = {}) const {
    std::string expected = "an array of 3 numbers [";
    expected += unit;
    expected += "]";
    if (!Has(key) && fallback) return *fallback;
    const json& v = Required(key, expected);
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
      FailType(Path(key), v, expected);
    }
    return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  }

  // An array (possibly absent: empty).
  const json& Array(std::string_view key, bool required, std::string_view what) const {
    static const json kEmpty = json::array();
    if (!Has(key) && !required) return kEmpty;
    const json& v = Required(key, what);
    if (!v.is_array()) FailType(Path(key), v, std::string(what));
    return v;
  }

 private:
  const json& j_;
  std::string path_;
};

// The string at key of object j, one of choices, read before the other keys are checked
// (the choice decides which keys are allowed).
std::string PeekChoice(const json& j, const std::string& path, std::string_view key,
                       const std::vector<std::string_view>& choices) {
  if (!j.is_object()) FailType(path, j, "an object");
  std::vector<std::string_view> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  keys.push_back(key);
  return ObjectReader(j, path, keys).Choice(key, choices);
}

TimeFunction ReadTimeFunction(const ObjectReader& parent, std::string_view key) {
  if (!parent.Has(key)) return TimeFunction::Constant();
  const std::string path = parent.Path(key);
  const json& j = parent.Required(key, "a time function");
  if (!j.is_object()) FailType(path, j, "an object {\"type\": \"constant\"} or {\"type\": \"ramp\", \"t0\": s, \"t1\": s}");
  const std::string type = PeekChoice(j, path, "type", {"constant", "ramp"});
  if (type == "constant") {
    ObjectReader(j, path, {"type"});
    return TimeFunction::Constant();
  }
  const ObjectReader r(j, path, {"type", "t0", "t1"});
  const double t0 = r.Number("t0", "s");
  const double t1 = r.Number("t1", "s");
  std::string requirement = "> t0 = ";
  requirement += WithUnit(t0, "s");
  Require(t1 > t0, r.Path("t1"), t1, "s", requirement);
  return TimeFunction::Ramp(t0, t1);
}

ojson WriteTimeFunction(const TimeFunction& f) {
  if (f.kind == TimeFunction::Kind::kConstant) return {{"type", "constant"}};
  return {{"type", "ramp"}, {"t0", f.t0}, {"t1", f.t1}};
}

ojson Values(const Vec3& v) { return ojson::array({v.x(), v.y(), v.z()}); }

NodeRef ReadNode(const ObjectReader& r, std::string_view key, bool allow_ground,
                 std::optional<NodeRef> fallback = {}) {
  if (!r.Has(key) && fallback) return *fallback;
  const std::string text = r.String(key);
  NodeRef ref = ParseNodeRef(text, r.Path(key));
  if (ref.is_ground() && !allow_ground) Fail(r.Path(key), "'ground' is not allowed here, expected a body node");
  return ref;
}

MaterialEntry ReadMaterial(const json& j, const std::string& path) {
  const ObjectReader r(j, path, {"name", "E", "nu", "rho", "damping"});
  MaterialEntry m;
  m.name = r.String("name");
  if (m.name.empty()) Fail(r.Path("name"), "empty, expected a name");
  m.material.E = r.Number("E", "Pa");
  Require(m.material.E > 0.0, r.Path("E"), m.material.E, "Pa", "> 0");
  m.material.nu = r.Number("nu", "-");
  Require(m.material.nu >= 0.0 && m.material.nu < 0.5, r.Path("nu"), m.material.nu, "", "in [0, 0.5)");
  m.material.rho = r.Number("rho", "kg/m3");
  Require(m.material.rho > 0.0, r.Path("rho"), m.material.rho, "kg/m3", "> 0");
  m.material.damping = r.Number("damping", "s", 0.0);
  Require(m.material.damping >= 0.0, r.Path("damping"), m.material.damping, "s", ">= 0");
  Prefixed(path, [&]() { Validate(m.material); });
  return m;
}

BodyEntry ReadBody(const json& j, const std::string& path) {
  const ObjectReader r(j, path, {"name", "material", "start", "axis", "y_axis", "length", "elements", "section", "taper",
                                 "formulation", "quadrature"});
  BodyEntry b;
  TaperedBeamSpec& s = b.spec;
  s.name = r.String("name");
  b.material = r.String("material");
  s.start = r.Vector("start", "m", Vec3::Zero());
  s.axis = r.Vector("axis", "-", Vec3::UnitX());
  s.y_axis = r.Vector("y_axis", "-", Vec3::UnitY());
  s.length = r.Number("length", "m");
  Require(s.length > 0.0, r.Path("length"), s.length, "m", "> 0");
  s.elements = r.Integer("elements");
  if (s.elements < 1 || s.elements > kMaxElements) {
    Fail(r.Path("elements"), std::to_string(s.elements) + ", must be in [1, " + std::to_string(kMaxElements) + "]");
  }
  // Section sides at the start (a0, b0) and the end (a1, b1).
  const std::string section_path = r.Path("section");
  const ObjectReader sec(r.Required("section", "an object {a0, a1, b0, b1} [m]"), section_path, {"a0", "a1", "b0", "b1"});
  s.section.a0 = sec.Number("a0", "m");
  s.section.a1 = sec.Number("a1", "m");
  s.section.b0 = sec.Number("b0", "m");
  s.section.b1 = sec.Number("b1", "m");
  Require(s.section.a0 > 0.0, sec.Path("a0"), s.section.a0, "m", "> 0");
  Require(s.section.a1 > 0.0, sec.Path("a1"), s.section.a1, "m", "> 0");
  Require(s.section.b0 > 0.0, sec.Path("b0"), s.section.b0, "m", "> 0");
  Require(s.section.b1 > 0.0, sec.Path("b1"), s.section.b1, "m", "> 0");
  s.taper = ParseTaper(r.Choice("taper", {"I", "II", "II-consistent"}, std::string("II")));
  s.formulation = ParseFormulation(r.Choice("formulation", {"continuum", "enhanced"}, std::string("continuum")));
  // Gauss points per direction: an array of 3 integers in [1, kMaxGaussPoints].
  if (r.Has("quadrature")) {
    const json& q = r.Required("quadrature", "");
    const std::string expected = "an array of 3 integers nx, ny, nz in [1, " + std::to_string(kMaxGaussPoints) + "]";
    if (!q.is_array() || q.size() != 3) FailType(r.Path("quadrature"), q, expected);
    std::array<int, 3> n{};
    for (std::size_t i = 0; i < 3; ++i) {
      if (!q[i].is_number_integer()) FailType(Item(r.Path("quadrature"), i), q[i], expected);
      const long long v = q[i].get<long long>();
      if (v < 1 || v > kMaxGaussPoints) Fail(Item(r.Path("quadrature"), i), std::to_string(v) + ", must be in [1, " +
                                                                            std::to_string(kMaxGaussPoints) + "]");
      n[i] = static_cast<int>(v);
    }
    s.quadrature = Quadrature{n[0], n[1], n[2]};
  }
  return b;
}

JointEntry ReadJoint(const json& j, const std::string& path) {
  if (!j.is_object()) FailType(path, j, "an object");
  const std::string kind = PeekChoice(j, path, "type", kJointKinds);
  // Keys of each kind.
  std::vector<std::string_view> keys = {"type", "name", "node", "to"};
  if (kind == "spherical") keys.push_back("point");
  if (kind == "roller") keys.insert(keys.end(), {"fix", "point"});
  if (kind == "revolute") keys.insert(keys.end(), {"axis", "point"});
  if (kind == "prescribed") keys.insert(keys.end(), {"component", "value", "amplitude", "function"});
  const ObjectReader r(j, path, keys);
  JointEntry e;
  e.kind = kind;
  e.name = r.String("name", std::string());
  e.node = ReadNode(r, "node", false);
  const bool two_nodes = kind == "node-spherical" || kind == "weld";
  if (two_nodes) {
    e.other = ReadNode(r, "to", true);
    if (e.other.is_ground()) {
      Fail(r.Path("to"), "'ground': a " + kind + " joint connects two body nodes (use " +
                             (kind == "weld" ? std::string("clamp") : std::string("spherical")) + " for ground)");
    }
  } else {
    e.other = ReadNode(r, "to", true, NodeRef::Ground());
    if (!e.other.is_ground()) Fail(r.Path("to"), "'" + e.other.ToString() + "', a " + kind + " joint attaches to 'ground'");
  }
  if (r.Has("point")) {
    e.has_point = true;
    e.point = r.Vector("point", "m");
  }
  if (kind == "roller") {
    const json& fix = r.Array("fix", true, "an array of fixed components among \"x\", \"y\", \"z\"");
    if (fix.empty()) Fail(r.Path("fix"), "[], expected at least one of \"x\", \"y\", \"z\"");
    for (std::size_t i = 0; i < fix.size(); ++i) {
      const std::string p = Item(r.Path("fix"), i);
      if (!fix[i].is_string()) FailType(p, fix[i], "\"x\", \"y\" or \"z\"");
      const std::string c = fix[i].get<std::string>();
      if (c != "x" && c != "y" && c != "z") Fail(p, "'" + c + "', expected \"x\", \"y\" or \"z\"");
      const std::size_t k = static_cast<std::size_t>(c[0] - 'x');
      if (e.fixed[k]) Fail(p, "'" + c + "' given twice");
      e.fixed[k] = true;
    }
  }
  if (kind == "revolute") {
    e.axis = r.Vector("axis", "-");
    if (!(e.axis.norm() > kMinDirectionNorm)) Fail(r.Path("axis"), FormatVector(e.axis) + ", must be nonzero");
  }
  if (kind == "prescribed") {
    e.component = r.Integer("component");
    if (e.component < 0 || e.component >= kNodeDofs) {
      Fail(r.Path("component"), std::to_string(e.component) + ", must be in [0, 11] ([r, r_x, r_y, r_z] order)");
    }
    if (r.Has("value")) {
      e.has_value = true;
      e.value = r.Number("value", "m or -");
    }
    e.amplitude = r.Number("amplitude", "m or -");
    e.function = ReadTimeFunction(r, "function");
  }
  return e;
}

LoadEntry ReadLoad(const json& j, const std::string& path) {
  if (!j.is_object()) FailType(path, j, "an object");
  const std::string type =
      PeekChoice(j, path, "type", {"gravity", "force", "moment"});
  LoadEntry l;
  if (type == "gravity") {
    const ObjectReader r(j, path, {"type", "g", "function"});
    l.type = LoadEntry::Type::kGravity;
    l.value = r.Vector("g", "m/s2");
    l.function = ReadTimeFunction(r, "function");
  } else {
    const ObjectReader r(j, path, {"type", "node", type, "function"});
    l.type = type == "force" ? LoadEntry::Type::kForce : LoadEntry::Type::kMoment;
    l.node = ReadNode(r, "node", false);
    l.value = r.Vector(type, type == "force" ? "N" : "N m");
    l.function = ReadTimeFunction(r, "function");
  }
  return l;
}

const std::vector<std::string_view> kStaticKeys = {"load_steps", "min_step_fraction", "max_iterations", "max_steps",
                                                   "max_seconds", "tolerance",        "time",           "line_search"};

StaticSettings ReadStaticSettings(const ObjectReader& r) {
  StaticSettings s;
  s.load_steps = r.Integer("load_steps", s.load_steps);
  s.min_step_fraction = r.Number("min_step_fraction", "-", s.min_step_fraction);
  s.max_iterations = r.Integer("max_iterations", s.max_iterations);
  s.max_steps = r.Long("max_steps", s.max_steps);
  if (r.Has("max_seconds")) {
    s.max_seconds = r.Number("max_seconds", "s");
    Require(s.max_seconds > 0.0, r.Path("max_seconds"), s.max_seconds, "s", "> 0");
  }
  s.tolerance = r.Number("tolerance", "-", s.tolerance);
  s.time = r.Number("time", "s", s.time);
  s.line_search = r.Boolean("line_search", s.line_search);
  Prefixed(r.path(), [&]() { Validate(s); });
  return s;
}

void WriteStaticSettings(const StaticSettings& s, ojson& j) {
  j["load_steps"] = s.load_steps;
  j["min_step_fraction"] = s.min_step_fraction;
  j["max_iterations"] = s.max_iterations;
  j["max_steps"] = s.max_steps;
  if (std::isfinite(s.max_seconds)) j["max_seconds"] = s.max_seconds;
  j["tolerance"] = s.tolerance;
  j["time"] = s.time;
  j["line_search"] = s.line_search;
}

AnalysisEntry ReadAnalysis(const json& j, const std::string& path) {
  if (!j.is_object()) FailType(path, j, "an object");
  AnalysisEntry a;
  const std::string type = PeekChoice(j, path, "type", {"static", "dynamic", "modal"});
  if (type == "static") {
    std::vector<std::string_view> keys = {"type"};
    keys.insert(keys.end(), kStaticKeys.begin(), kStaticKeys.end());
    const ObjectReader r(j, path, keys);
    a.type = AnalysisEntry::Type::kStatic;
    a.statics = ReadStaticSettings(r);
  } else if (type == "dynamic") {
    a.type = AnalysisEntry::Type::kDynamic;
    // The integrator decides which settings are allowed.
    a.integrator = PeekChoice(j, path, "integrator", kIntegrators);
    const bool ida = a.integrator == "ida";
    std::vector<std::string_view> keys = {"type",        "integrator", "t0",   "t_end", "output_dt",
                                          "max_seconds", "max_steps",  "rtol", "max_iterations"};
    if (ida) {
      keys.insert(keys.end(), {"atol", "atol_position", "atol_slope", "atol_velocity", "atol_multiplier", "max_step",
                               "min_step", "max_order", "delta_cj", "linear_solver", "dense_threshold", "output_every_step",
                               "slope_rate_error_test"});
    } else {
      keys.insert(keys.end(), {"dt", "rho_inf", "alpha", "beta", "gamma", "newton", "halve_on_failure", "max_halvings"});
    }
    const ObjectReader r(j, path, keys);
    DynamicSettings& d = a.dynamic;
    d.t0 = r.Number("t0", "s", 0.0);
    d.t_end = r.Number("t_end", "s");
    std::string after = "> t0 = ";
    after += WithUnit(d.t0, "s");
    Require(d.t_end > d.t0, r.Path("t_end"), d.t_end, "s", after);
    d.output_dt = r.Number("output_dt", "s");
    Require(d.output_dt > 0.0, r.Path("output_dt"), d.output_dt, "s", "> 0");
    if (r.Has("max_seconds")) {
      d.max_seconds = r.Number("max_seconds", "s");
      Require(d.max_seconds > 0.0, r.Path("max_seconds"), d.max_seconds, "s", "> 0");
    }
    d.max_steps = r.Long("max_steps", d.max_steps);
    Prefixed(path, [&]() { Validate(d, 0); });
    if (ida) {
      IdaSettings& s = a.ida;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      s.rtol = r.Number("rtol", "-", s.rtol);
      s.atol = r.Number("atol", "-", nan);
      s.atol_position = r.Number("atol_position", "m", nan);
      s.atol_slope = r.Number("atol_slope", "-", nan);
      s.atol_velocity = r.Number("atol_velocity", "m/s", nan);
      s.atol_multiplier = r.Number("atol_multiplier", "N", nan);
      s.max_step = r.Number("max_step", "s", s.max_step);
      s.min_step = r.Number("min_step", "s", s.min_step);
      s.max_order = r.Integer("max_order", s.max_order);
      s.max_iterations = r.Integer("max_iterations", s.max_iterations);
      s.delta_cj = r.Number("delta_cj", "-", s.delta_cj);
      const std::string solver = r.Choice("linear_solver", {"auto", "dense", "klu"}, std::string("auto"));
      s.linear_solver = solver == "dense" ? IdaSettings::LinearSolver::kDense
                        : solver == "klu" ? IdaSettings::LinearSolver::kKlu
                                          : IdaSettings::LinearSolver::kAuto;
      s.dense_threshold = r.Integer("dense_threshold", s.dense_threshold);
      if (s.dense_threshold < 0) Fail(r.Path("dense_threshold"), std::to_string(s.dense_threshold) + ", must be >= 0");
      s.output_every_step = r.Boolean("output_every_step", s.output_every_step);
      s.slope_rate_error_test = r.Boolean("slope_rate_error_test", s.slope_rate_error_test);
      Prefixed(path, [&]() { Validate(s); });
    } else {
      GeneralizedAlphaSettings& s = a.alpha;
      s.scheme = ParseAlphaScheme(a.integrator);
      s.dt = r.Number("dt", "s", s.dt);
      s.rho_inf = r.Number("rho_inf", "-", s.rho_inf);
      s.alpha = r.Number("alpha", "-", s.alpha);
      s.beta = r.Number("beta", "-", s.beta);
      s.gamma = r.Number("gamma", "-", s.gamma);
      s.rtol = r.Number("rtol", "-", s.rtol);
      s.max_iterations = r.Integer("max_iterations", s.max_iterations);
      if (r.Has("newton")) {
        const std::string newton = r.String("newton");
        try {
          s.newton = ParseNewtonUpdate(newton);
        } catch (const std::invalid_argument&) {
          Fail(r.Path("newton"), "'" + newton + "', expected one of: full, per-step, reuse");
        }
      }
      s.halve_on_failure = r.Boolean("halve_on_failure", s.halve_on_failure);
      s.max_halvings = r.Integer("max_halvings", s.max_halvings);
      Prefixed(path, [&]() { Validate(s); });
      std::string limit = "<= t_end - t0 = ";
      limit += WithUnit(d.t_end - d.t0, "s");
      Require(s.dt <= d.t_end - d.t0, r.Path("dt"), s.dt, "s", limit);
    }
  } else {
    const ObjectReader r(j, path,
                         {"type", "modes", "solver", "dense_max_dofs", "shift", "tolerance", "max_iterations",
                          "rigid_threshold", "prestress"});
    a.type = AnalysisEntry::Type::kModal;
    ModalSettings& m = a.modal;
    m.modes = r.Integer("modes", m.modes);
    if (m.modes < 1) Fail(r.Path("modes"), std::to_string(m.modes) + ", must be >= 1");
    const std::string solver = r.Choice("solver", {"auto", "dense", "sparse"}, std::string("auto"));
    m.solver = solver == "dense"    ? ModalSettings::Solver::kDense
               : solver == "sparse" ? ModalSettings::Solver::kSparse
                                    : ModalSettings::Solver::kAuto;
    m.dense_max_dofs = r.Integer("dense_max_dofs", m.dense_max_dofs);
    if (m.dense_max_dofs < 1) Fail(r.Path("dense_max_dofs"), std::to_string(m.dense_max_dofs) + ", must be >= 1");
    m.shift = r.Number("shift", "rad2/s2", m.shift);
    m.tolerance = r.Number("tolerance", "-", m.tolerance);
    Require(m.tolerance > 0.0 && m.tolerance < 1.0, r.Path("tolerance"), m.tolerance, "", "in (0, 1)");
    m.max_iterations = r.Integer("max_iterations", m.max_iterations);
    if (m.max_iterations < 1) Fail(r.Path("max_iterations"), std::to_string(m.max_iterations) + ", must be >= 1");
    m.rigid_threshold = r.Number("rigid_threshold", "-", m.rigid_threshold);
    Require(m.rigid_threshold >= 0.0 && m.rigid_threshold < 1.0, r.Path("rigid_threshold"), m.rigid_threshold, "",
            "in [0, 1)");
    if (r.Has("prestress")) {
      a.prestress = true;
      a.statics = ReadStaticSettings(ObjectReader(r.Required("prestress", ""), r.Path("prestress"), kStaticKeys));
    }
  }
  return a;
}

const std::vector<std::string_view> kProbeTypes = {"position", "displacement", "rotation",
                                                   "velocity", "reaction",     "energy"};

ProbeEntry ReadProbe(const json& j, const std::string& path) {
  if (!j.is_object()) FailType(path, j, "an object");
  const std::string type = PeekChoice(j, path, "type", kProbeTypes);
  ProbeEntry p;
  p.type = static_cast<ProbeEntry::Type>(std::find(kProbeTypes.begin(), kProbeTypes.end(), type) - kProbeTypes.begin());
  if (p.type == ProbeEntry::Type::kEnergy) {
    const ObjectReader r(j, path, {"type", "name"});
    p.name = r.String("name", std::string());
  } else if (p.type == ProbeEntry::Type::kReaction) {
    const ObjectReader r(j, path, {"type", "name", "joint"});
    p.name = r.String("name", std::string());
    p.joint = r.String("joint");
  } else {
    const ObjectReader r(j, path, {"type", "name", "node"});
    p.name = r.String("name", std::string());
    p.node = ReadNode(r, "node", false);
  }
  return p;
}

OutputEntry ReadOutputs(const json& j, const std::string& path) {
  const ObjectReader r(j, path, {"summary", "csv", "vtk", "probes"});
  OutputEntry o;
  o.summary = r.String("summary", o.summary);
  o.csv = r.String("csv", o.csv);
  o.vtk = r.String("vtk", o.vtk);
  if (o.summary.empty()) Fail(r.Path("summary"), "empty, expected a file name");
  if (o.csv.empty()) Fail(r.Path("csv"), "empty, expected a file name");
  const json& probes = r.Array("probes", false, "an array of probes");
  for (std::size_t i = 0; i < probes.size(); ++i) o.probes.push_back(ReadProbe(probes[i], Item(r.Path("probes"), i)));
  return o;
}

const BodyEntry* FindBody(const ModelFile& f, const std::string& name) {
  for (const BodyEntry& b : f.bodies) {
    if (b.spec.name == name) return &b;
  }
  return nullptr;
}

std::vector<std::string> BodyNames(const ModelFile& f) {
  std::vector<std::string> names;
  for (const BodyEntry& b : f.bodies) names.push_back(b.spec.name);
  return names;
}

// A NodeRef names an existing body and a node index within it.
void CheckNodeRef(const ModelFile& f, const NodeRef& ref, const std::string& path) {
  if (ref.is_ground()) return;
  const BodyEntry* body = FindBody(f, ref.body);
  if (body == nullptr) {
    Fail(path, "'" + ref.ToString() + "': no body named '" + ref.body + "' (bodies: " + Join(BodyNames(f)) + ")");
  }
  if (ref.where == NodeRef::Where::kIndex && (ref.index < 0 || ref.index > body->spec.elements)) {
    Fail(path, "'" + ref.ToString() + "': node index " + std::to_string(ref.index) + " out of range (body '" +
                   ref.body + "' has nodes 0.." + std::to_string(body->spec.elements) + ")");
  }
}

// Global node of ref given the first global node of each body.
int GlobalNode(const ModelFile& f, const std::vector<int>& first_node, const NodeRef& ref) {
  for (std::size_t b = 0; b < f.bodies.size(); ++b) {
    if (f.bodies[b].spec.name != ref.body) continue;
    const int index = ref.where == NodeRef::Where::kStart ? 0
                      : ref.where == NodeRef::Where::kEnd ? f.bodies[b].spec.elements
                                                          : ref.index;
    return first_node[b] + index;
  }
  return -1;
}

}  // namespace

std::string NodeRef::ToString() const {
  switch (where) {
    case Where::kGround: return "ground";
    case Where::kStart: return body + ":start";
    case Where::kEnd: return body + ":end";
    case Where::kIndex: return body + ":" + std::to_string(index);
  }
  return "ground";
}

NodeRef ParseNodeRef(const std::string& text, const std::string& path) {
  if (text == "ground") return NodeRef::Ground();
  const std::size_t colon = text.rfind(':');
  const std::string expected = "', expected \"BODY:INDEX\", \"BODY:start\", \"BODY:end\" or \"ground\"";
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) Fail(path, "'" + text + expected);
  const std::string body = text.substr(0, colon), where = text.substr(colon + 1);
  if (where == "start") return NodeRef::Start(body);
  if (where == "end") return NodeRef::End(body);
  if (where.size() > 9 || !std::all_of(where.begin(), where.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    Fail(path, "'" + text + expected);
  }
  return NodeRef::Index(body, std::stoi(where));
}

std::string ToString(ProbeEntry::Type type) { return std::string(kProbeTypes[static_cast<std::size_t>(type)]); }

std::string ProbeName(const ProbeEntry& probe, int index) {
  if (!probe.name.empty()) return probe.name;
  std::string name = ToString(probe.type);
  if (probe.type == ProbeEntry::Type::kReaction) {
    name += "_";
    name += probe.joint;
  } else if (probe.type != ProbeEntry::Type::kEnergy) {
    std::string node = probe.node.ToString();
    std::replace(node.begin(), node.end(), ':', '_');
    name += "_";
    name += node;
  } else if (index > 0) {
    name += "_";
    name += std::to_string(index);
  }
  return name;
}

ModelFile ReadModelFile(const json& j) {
  const ObjectReader top(j, "", {"version", "title", "materials", "bodies", "joints", "loads", "analysis", "outputs"});
  ModelFile f;
  if (top.Has("version")) {
    const int version = top.Integer("version");
    if (version != kModelFileVersion) {
      Fail("version", std::to_string(version) + ", expected " + std::to_string(kModelFileVersion));
    }
  }
  f.title = top.String("title", std::string());
  const json& materials = top.Array("materials", true, "an array of materials");
  for (std::size_t i = 0; i < materials.size(); ++i) f.materials.push_back(ReadMaterial(materials[i], Item("materials", i)));
  const json& bodies = top.Array("bodies", true, "an array of bodies");
  for (std::size_t i = 0; i < bodies.size(); ++i) f.bodies.push_back(ReadBody(bodies[i], Item("bodies", i)));
  const json& joints = top.Array("joints", false, "an array of joints");
  for (std::size_t i = 0; i < joints.size(); ++i) f.joints.push_back(ReadJoint(joints[i], Item("joints", i)));
  const json& loads = top.Array("loads", false, "an array of loads");
  for (std::size_t i = 0; i < loads.size(); ++i) f.loads.push_back(ReadLoad(loads[i], Item("loads", i)));
  f.analysis = ReadAnalysis(top.Required("analysis", "an object with \"type\": static, dynamic or modal"), "analysis");
  if (top.Has("outputs")) f.outputs = ReadOutputs(top.Required("outputs", ""), "outputs");
  ValidateModelFile(f);
  return f;
}

ModelFile ReadModelFileText(const std::string& text) {
  // Duplicate keys are errors (nlohmann keeps the last one silently): one key set per open object.
  // Nesting is bounded while parsing (kMaxJsonDepth).
  std::vector<std::set<std::string>> open;
  const json::parser_callback_t check = [&open](int depth, json::parse_event_t event, json& parsed) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth) {
      throw std::invalid_argument("invalid JSON: arrays and objects nested more than " + std::to_string(kMaxJsonDepth) +
                                  " levels deep (a model file needs 4)");
    }
    if (event == json::parse_event_t::object_start) open.emplace_back();
    if (event == json::parse_event_t::object_end && !open.empty()) open.pop_back();
    if (event == json::parse_event_t::key && !open.empty() && !open.back().insert(parsed.get<std::string>()).second) {
      throw std::invalid_argument("invalid JSON: duplicate key '" + parsed.get<std::string>() + "'");
    }
    return true;
  };
  json j;
  try {
    j = json::parse(text, check);
  } catch (const json::exception& e) {
    // Syntax errors, and numbers out of the double range ("1e400": out_of_range.406).
    std::string message = "invalid JSON: ";
    message += e.what();
    throw std::invalid_argument(message);
  }
  return ReadModelFile(j);
}

ModelFile LoadModelFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return ReadModelFileText(text.str());
}

void ValidateModelFile(const ModelFile& f) {
  // Materials and bodies: unique names, existing materials, valid frames.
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
    const std::string& name = b.spec.name;
    if (name.empty() || name == "ground" || name.find(':') != std::string::npos) {
      Fail(path + ".name", "'" + name + "', expected a nonempty name without ':' other than 'ground'");
    }
    if (!names.insert(name).second) Fail(path + ".name", "'" + name + "' is used twice");
    const bool known = std::any_of(f.materials.begin(), f.materials.end(),
                                   [&](const MaterialEntry& m) { return m.name == b.material; });
    if (!known) {
      std::vector<std::string> materials;
      for (const MaterialEntry& m : f.materials) materials.push_back(m.name);
      Fail(path + ".material", "'" + b.material + "': no material of that name (materials: " + Join(materials) + ")");
    }
    if (!(b.spec.axis.norm() > kMinDirectionNorm)) Fail(path + ".axis", FormatVector(b.spec.axis) + ", must be nonzero");
    const Vec3 axis = b.spec.axis.normalized();
    if (!(b.spec.y_axis.norm() > kMinDirectionNorm) ||
        (b.spec.y_axis.normalized() - b.spec.y_axis.normalized().dot(axis) * axis).norm() < kParallelLimit) {
      Fail(path + ".y_axis", FormatVector(b.spec.y_axis) + ", must be nonzero and not parallel to axis " +
                                 FormatVector(b.spec.axis));
    }
  }
  // Joints: unique names, nodes that exist.
  names.clear();
  for (std::size_t i = 0; i < f.joints.size(); ++i) {
    const JointEntry& jt = f.joints[i];
    const std::string path = Item("joints", i);
    if (std::find(kJointKinds.begin(), kJointKinds.end(), jt.kind) == kJointKinds.end()) {
      Fail(path + ".type", "'" + jt.kind + "', expected one of: " + Join(kJointKinds));
    }
    if (!jt.name.empty() && !names.insert(jt.name).second) Fail(path + ".name", "'" + jt.name + "' is used twice");
    if (jt.node.is_ground()) Fail(path + ".node", "'ground' is not allowed here, expected a body node");
    CheckNodeRef(f, jt.node, path + ".node");
    CheckNodeRef(f, jt.other, path + ".to");
  }
  // Loads on existing nodes.
  for (std::size_t i = 0; i < f.loads.size(); ++i) {
    if (f.loads[i].type != LoadEntry::Type::kGravity) CheckNodeRef(f, f.loads[i].node, Item("loads", i) + ".node");
  }
  // Probes: existing nodes and joints, velocities only in dynamics.
  for (std::size_t i = 0; i < f.outputs.probes.size(); ++i) {
    const ProbeEntry& p = f.outputs.probes[i];
    const std::string path = Item("outputs.probes", i);
    if (p.type == ProbeEntry::Type::kReaction) {
      if (!names.contains(p.joint)) {
        Fail(path + ".joint", "'" + p.joint + "': no joint of that name (give the joint a \"name\")");
      }
    } else if (p.type != ProbeEntry::Type::kEnergy) {
      CheckNodeRef(f, p.node, path + ".node");
    }
    if (p.type == ProbeEntry::Type::kVelocity && f.analysis.type != AnalysisEntry::Type::kDynamic) {
      Fail(path + ".type", "'velocity' needs a dynamic analysis");
    }
  }
  std::set<std::string> probe_names;
  for (std::size_t i = 0; i < f.outputs.probes.size(); ++i) {
    const std::string name = ProbeName(f.outputs.probes[i], static_cast<int>(i));
    if (!probe_names.insert(name).second) Fail(Item("outputs.probes", i) + ".name", "'" + name + "' is used twice");
  }
}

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
    j["bodies"].push_back({{"name", s.name},
                           {"material", b.material},
                           {"start", Values(s.start)},
                           {"axis", Values(s.axis)},
                           {"y_axis", Values(s.y_axis)},
                           {"length", s.length},
                           {"elements", s.elements},
                           {"section", {{"a0", s.section.a0}, {"a1", s.section.a1}, {"b0", s.section.b0}, {"b1", s.section.b1}}},
                           {"taper", std::string(ToString(s.taper))},
                           {"formulation", std::string(ToString(s.formulation))},
                           {"quadrature", {s.quadrature.nx, s.quadrature.ny, s.quadrature.nz}}});
  }
  j["joints"] = ojson::array();
  for (const JointEntry& e : f.joints) {
    ojson jt = {{"type", e.kind}, {"node", e.node.ToString()}, {"to", e.other.ToString()}};
    if (!e.name.empty()) jt["name"] = e.name;
    if (e.has_point && (e.kind == "spherical" || e.kind == "roller" || e.kind == "revolute")) jt["point"] = Values(e.point);
    if (e.kind == "roller") {
      jt["fix"] = ojson::array();
      for (std::size_t k = 0; k < 3; ++k) {
        if (e.fixed[k]) jt["fix"].push_back(std::string(1, static_cast<char>('x' + k)));
      }
    }
    if (e.kind == "revolute") jt["axis"] = Values(e.axis);
    if (e.kind == "prescribed") {
      jt["component"] = e.component;
      if (e.has_value) jt["value"] = e.value;
      jt["amplitude"] = e.amplitude;
      jt["function"] = WriteTimeFunction(e.function);
    }
    j["joints"].push_back(jt);
  }
  j["loads"] = ojson::array();
  for (const LoadEntry& l : f.loads) {
    ojson jl;
    if (l.type == LoadEntry::Type::kGravity) {
      jl = {{"type", "gravity"}, {"g", Values(l.value)}};
    } else {
      const std::string type = l.type == LoadEntry::Type::kForce ? "force" : "moment";
      jl = {{"type", type}, {"node", l.node.ToString()}, {type, Values(l.value)}};
    }
    if (l.function.kind != TimeFunction::Kind::kConstant) jl["function"] = WriteTimeFunction(l.function);
    j["loads"].push_back(jl);
  }
  // Analysis: the settings of its type only; NaN (derived) and infinite (no limit) are omitted.
  const AnalysisEntry& a = f.analysis;
  ojson ja;
  if (a.type == AnalysisEntry::Type::kStatic) {
    ja["type"] = "static";
    WriteStaticSettings(a.statics, ja);
  } else if (a.type == AnalysisEntry::Type::kDynamic) {
    ja = {{"type", "dynamic"}, {"integrator", a.integrator}, {"t0", a.dynamic.t0}, {"t_end", a.dynamic.t_end},
          {"output_dt", a.dynamic.output_dt}};
    if (std::isfinite(a.dynamic.max_seconds)) ja["max_seconds"] = a.dynamic.max_seconds;
    ja["max_steps"] = a.dynamic.max_steps;
    if (a.integrator == "ida") {
      const IdaSettings& s = a.ida;
      ja["rtol"] = s.rtol;
      const std::pair<const char*, double> atols[] = {{"atol", s.atol},
                                                      {"atol_position", s.atol_position},
                                                      {"atol_slope", s.atol_slope},
                                                      {"atol_velocity", s.atol_velocity},
                                                      {"atol_multiplier", s.atol_multiplier}};
      for (const auto& [key, value] : atols) {
        if (std::isfinite(value)) ja[key] = value;
      }
      ja["max_step"] = s.max_step;
      ja["min_step"] = s.min_step;
      ja["max_order"] = s.max_order;
      ja["max_iterations"] = s.max_iterations;
      ja["delta_cj"] = s.delta_cj;
      ja["linear_solver"] = s.linear_solver == IdaSettings::LinearSolver::kDense ? "dense"
                            : s.linear_solver == IdaSettings::LinearSolver::kKlu ? "klu"
                                                                                 : "auto";
      ja["dense_threshold"] = s.dense_threshold;
      ja["output_every_step"] = s.output_every_step;
      ja["slope_rate_error_test"] = s.slope_rate_error_test;
    } else {
      const GeneralizedAlphaSettings& s = a.alpha;
      ja["dt"] = s.dt;
      ja["rho_inf"] = s.rho_inf;
      ja["alpha"] = s.alpha;
      ja["beta"] = s.beta;
      ja["gamma"] = s.gamma;
      ja["rtol"] = s.rtol;
      ja["max_iterations"] = s.max_iterations;
      ja["newton"] = std::string(ToString(s.newton));
      ja["halve_on_failure"] = s.halve_on_failure;
      ja["max_halvings"] = s.max_halvings;
    }
  } else {
    const ModalSettings& m = a.modal;
    ja = {{"type", "modal"},
          {"modes", m.modes},
          {"solver", m.solver == ModalSettings::Solver::kDense    ? "dense"
                     : m.solver == ModalSettings::Solver::kSparse ? "sparse"
                                                                  : "auto"},
          {"dense_max_dofs", m.dense_max_dofs},
          {"shift", m.shift},
          {"tolerance", m.tolerance},
          {"max_iterations", m.max_iterations},
          {"rigid_threshold", m.rigid_threshold}};
    if (a.prestress) {
      ojson p = ojson::object();
      WriteStaticSettings(a.statics, p);
      ja["prestress"] = p;
    }
  }
  j["analysis"] = ja;
  ojson jo = {{"summary", f.outputs.summary}, {"csv", f.outputs.csv}, {"probes", ojson::array()}};
  if (!f.outputs.vtk.empty()) jo["vtk"] = f.outputs.vtk;
  for (const ProbeEntry& p : f.outputs.probes) {
    ojson jp = {{"type", ToString(p.type)}};
    if (!p.name.empty()) jp["name"] = p.name;
    if (p.type == ProbeEntry::Type::kReaction) {
      jp["joint"] = p.joint;
    } else if (p.type != ProbeEntry::Type::kEnergy) {
      jp["node"] = p.node.ToString();
    }
    jo["probes"].push_back(jp);
  }
  j["outputs"] = jo;
  return j;
}

void SaveModelFile(const ModelFile& file, const std::string& path) {
  // Next to the target, then renamed into place: an interrupted write never leaves a truncated file.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::invalid_argument(path + ": cannot open the file for writing");
    out << WriteModelFile(file).dump(2) << "\n";
    out.flush();
    if (!out) throw std::invalid_argument(path + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::invalid_argument(path + ": cannot rename the temporary file: " + ec.message());
}

int ResolveNode(const Model& model, const NodeRef& ref, const std::string& path) {
  if (ref.is_ground()) Fail(path, "'ground' is not a body node");
  for (const Body& body : model.bodies()) {
    if (body.name != ref.body) continue;
    const int count = static_cast<int>(body.nodes.size());
    const int index = ref.where == NodeRef::Where::kStart ? 0 : ref.where == NodeRef::Where::kEnd ? count - 1 : ref.index;
    if (index < 0 || index >= count) {
      Fail(path, "'" + ref.ToString() + "': node index " + std::to_string(index) + " out of range (body '" + ref.body +
                     "' has nodes 0.." + std::to_string(count - 1) + ")");
    }
    return body.nodes[static_cast<std::size_t>(index)];
  }
  Fail(path, "'" + ref.ToString() + "': no body named '" + ref.body + "'");
}

BuiltModel BuildModel(const ModelFile& f) {
  ValidateModelFile(f);
  BuiltModel built;
  Model& model = built.model;
  // Bodies in file order, each with its material and unit directions.
  std::vector<int> first_node;
  for (std::size_t i = 0; i < f.bodies.size(); ++i) {
    TaperedBeamSpec spec = f.bodies[i].spec;
    for (const MaterialEntry& m : f.materials) {
      if (m.name == f.bodies[i].material) spec.material = m.material;
    }
    spec.axis = spec.axis.normalized();
    spec.y_axis = spec.y_axis.normalized();
    first_node.push_back(model.num_nodes());
    Prefixed(Item("bodies", i), [&]() { model.AddTaperedBeam(spec); });
  }
  // Joints in file order; defaults taken from the reference configuration.
  const Eigen::VectorXd& q0 = model.reference();
  for (std::size_t i = 0; i < f.joints.size(); ++i) {
    const JointEntry& e = f.joints[i];
    const int node = GlobalNode(f, first_node, e.node);
    const Vec3 point = e.has_point ? e.point : NodePosition(q0, node);
    std::unique_ptr<Constraint> c;
    Prefixed(Item("joints", i), [&]() {
      if (e.kind == "clamp") {
        c = MakeClamp(node, model.node_reference(node));
      } else if (e.kind == "spherical") {
        c = MakeSphericalToGround(node, point);
      } else if (e.kind == "roller") {
        c = MakeRoller(node, e.fixed, point);
      } else if (e.kind == "torsion-lock") {
        c = MakeTorsionLock(node, model.node_reference(node));
      } else if (e.kind == "revolute") {
        c = MakeRevoluteToGround(node, model.node_reference(node), point, e.axis);
      } else if (e.kind == "node-spherical") {
        c = MakeNodeSpherical(node, GlobalNode(f, first_node, e.other));
      } else if (e.kind == "weld") {
        c = MakeNodeWeld(node, GlobalNode(f, first_node, e.other));
      } else {
        const double value = e.has_value ? e.value : q0[NodeDof(node, e.component)];
        c = MakePrescribedMotion(node, e.component, value, e.amplitude, e.function);
      }
    });
    built.joint_constraint.push_back(model.AddConstraint(std::move(c)));
  }
  // Loads in file order.
  for (const LoadEntry& l : f.loads) {
    if (l.type == LoadEntry::Type::kGravity) {
      model.AddGravity({l.value, l.function});
    } else if (l.type == LoadEntry::Type::kForce) {
      model.AddNodalForce({GlobalNode(f, first_node, l.node), l.value, l.function});
    } else {
      model.AddNodalMoment({GlobalNode(f, first_node, l.node), l.value, l.function});
    }
  }
  Prefixed("model", [&]() { model.Validate(); });
  // Probe targets.
  for (const ProbeEntry& p : f.outputs.probes) {
    int node = -1, constraint = -1;
    if (p.type == ProbeEntry::Type::kReaction) {
      for (std::size_t i = 0; i < f.joints.size(); ++i) {
        if (f.joints[i].name == p.joint) constraint = built.joint_constraint[i];
      }
    } else if (p.type != ProbeEntry::Type::kEnergy) {
      node = GlobalNode(f, first_node, p.node);
    }
    built.probe_node.push_back(node);
    built.probe_constraint.push_back(constraint);
  }
  return built;
}

}  // namespace ancf
