// The registered kinds of model files (see model_kinds.hpp): one table entry a kind.
#include "engine/io/model_kinds.hpp"

#include <cmath>
#include <limits>

#include "constraints/all.hpp"
#include "engine/base/names.hpp"
#include "engine/model/dofs.hpp"
#include "engine/model/kinematics.hpp"

namespace ancf {
namespace {

using json_io::Fail;
using json_io::FailType;
using json_io::Item;
using json_io::json;
using json_io::ObjectReader;
using json_io::ojson;
using json_io::Prefixed;
using json_io::Values;

// ---- Time functions ----

// The table, built on first use (no order of static initialization to depend on).
const std::vector<TimeFunctionKind>& TimeFunctionTable() {
  static const std::vector<TimeFunctionKind> kinds = {
      {"constant",
       TimeFunction::Kind::kConstant,
       {},
       [](const ObjectReader&) { return TimeFunction::Constant(); },
       [](const TimeFunction&, ojson&) {}},
      {"ramp",
       TimeFunction::Kind::kRamp,
       {"t0", "t1"},
       [](const ObjectReader& r) { return TimeFunction::Ramp(r.Number("t0", "s"), r.Number("t1", "s")); },
       [](const TimeFunction& f, ojson& j) {
         j["t0"] = f.t0;
         j["t1"] = f.t1;
       }},
      {"harmonic",
       TimeFunction::Kind::kHarmonic,
       {"amplitude", "frequency", "phase", "offset"},
       [](const ObjectReader& r) {
         return TimeFunction::Harmonic(r.Number("amplitude", "-"), r.Number("frequency", "Hz"),
                                       r.Number("phase", "rad", 0.0), r.Number("offset", "-", 0.0));
       },
       [](const TimeFunction& f, ojson& j) {
         j["amplitude"] = f.amplitude;
         j["frequency"] = f.frequency;
         j["phase"] = f.phase;
         j["offset"] = f.offset;
       }},
      {"smooth-step",
       TimeFunction::Kind::kSmoothStep,
       {"t0", "t1"},
       [](const ObjectReader& r) { return TimeFunction::SmoothStep(r.Number("t0", "s"), r.Number("t1", "s")); },
       [](const TimeFunction& f, ojson& j) {
         j["t0"] = f.t0;
         j["t1"] = f.t1;
       }},
      {"table",
       TimeFunction::Kind::kTable,
       {"t", "f"},
       [](const ObjectReader& r) { return TimeFunction::Table(r.Numbers("t", "s"), r.Numbers("f", "-")); },
       [](const TimeFunction& f, ojson& j) {
         j["t"] = f.times;
         j["f"] = f.values;
       }},
      {"expression",
       TimeFunction::Kind::kExpression,
       {"f", "df", "ddf"},
       [](const ObjectReader& r) {
         return TimeFunction::Expression(r.String("f"), r.String("df", std::string()), r.String("ddf", std::string()));
       },
       [](const TimeFunction& f, ojson& j) {
         j["f"] = f.expression;
         if (!f.rate_expression.empty()) j["df"] = f.rate_expression;
         if (!f.acceleration_expression.empty()) j["ddf"] = f.acceleration_expression;
       }},
  };
  return kinds;
}

// ---- Joints ----

// The node's reference position, unless the joint gives its point.
Vec3 PointOf(const JointEntry& e, const JointContext& c) {
  return e.has_point ? e.point : NodePosition(c.model.reference(), c.node);
}

void ReadPoint(const ObjectReader& r, JointEntry& e) {
  if (!r.Has("point")) return;
  e.has_point = true;
  e.point = r.Vector("point", "m");
}

void WritePoint(const JointEntry& e, ojson& j) {
  if (e.has_point) j["point"] = Values(e.point);
}

void ReadNothing(const ObjectReader&, JointEntry&) {}
void WriteNothing(const JointEntry&, ojson&) {}

// The table, built on first use (no order of static initialization to depend on).
const std::vector<JointKind>& JointTable() {
  static const std::vector<JointKind> kinds = {
      {"clamp",
       {},
       false,
       "",
       ReadNothing,
       WriteNothing,
       [](const JointEntry&, const JointContext& c) { return MakeClamp(c.node, c.model.node_reference(c.node)); }},
      {"spherical",
       {"point"},
       false,
       "",
       ReadPoint,
       WritePoint,
       [](const JointEntry& e, const JointContext& c) { return MakeSphericalToGround(c.node, PointOf(e, c)); }},
      {"roller",
       {"fix", "point"},
       false,
       "",
       [](const ObjectReader& r, JointEntry& e) {
         // The fixed components: a list of "x", "y", "z", each at most once.
         const json& fix = r.Array("fix", true, "an array of fixed components among \"x\", \"y\", \"z\"");
         for (std::size_t i = 0; i < fix.size(); ++i) {
           const std::string p = Item(r.Path("fix"), i);
           if (!fix[i].is_string()) FailType(p, fix[i], "\"x\", \"y\" or \"z\"");
           const std::string c = fix[i].get<std::string>();
           if (c != "x" && c != "y" && c != "z") Fail(p, "'" + c + "', expected \"x\", \"y\" or \"z\"");
           const auto k = static_cast<std::size_t>(c[0] - 'x');
           if (e.fixed[k]) Fail(p, "'" + c + "' given twice");
           e.fixed[k] = true;
         }
         ReadPoint(r, e);
       },
       [](const JointEntry& e, ojson& j) {
         WritePoint(e, j);
         j["fix"] = ojson::array();
         for (std::size_t k = 0; k < 3; ++k) {
           if (e.fixed[k]) j["fix"].push_back(std::string(1, static_cast<char>('x' + k)));
         }
       },
       [](const JointEntry& e, const JointContext& c) { return MakeRoller(c.node, e.fixed, PointOf(e, c)); }},
      {"torsion-lock",
       {},
       false,
       "",
       ReadNothing,
       WriteNothing,
       [](const JointEntry&, const JointContext& c) {
         return MakeTorsionLock(c.node, c.model.node_reference(c.node));
       }},
      {"revolute",
       {"axis", "point"},
       false,
       "",
       [](const ObjectReader& r, JointEntry& e) {
         e.axis = r.Vector("axis", "-");
         ReadPoint(r, e);
       },
       [](const JointEntry& e, ojson& j) {
         WritePoint(e, j);
         j["axis"] = Values(e.axis);
       },
       [](const JointEntry& e, const JointContext& c) {
         return MakeRevoluteToGround(c.node, c.model.node_reference(c.node), PointOf(e, c), e.axis);
       }},
      {"node-spherical",
       {},
       true,
       "spherical",
       ReadNothing,
       WriteNothing,
       [](const JointEntry&, const JointContext& c) { return MakeNodeSpherical(c.node, c.other); }},
      {"weld",
       {},
       true,
       "clamp",
       ReadNothing,
       WriteNothing,
       [](const JointEntry&, const JointContext& c) { return MakeNodeWeld(c.node, c.other); }},
      {"prescribed",
       {"component", "value", "amplitude", "function"},
       false,
       "",
       [](const ObjectReader& r, JointEntry& e) {
         e.component = r.Integer("component");
         if (r.Has("value")) {
           e.has_value = true;
           e.value = r.Number("value", "m or -");
         }
         e.amplitude = r.Number("amplitude", "m or -");
         e.function = ReadTimeFunction(r, "function");
       },
       [](const JointEntry& e, ojson& j) {
         j["component"] = e.component;
         if (e.has_value) j["value"] = e.value;
         j["amplitude"] = e.amplitude;
         j["function"] = WriteTimeFunction(e.function);
       },
       [](const JointEntry& e, const JointContext& c) {
         // The reference value of the coordinate (when it exists: the factory checks the component).
         const bool exists = e.component >= 0 && e.component < kNodeDofs;
         const double value = e.has_value ? e.value : exists ? c.model.reference()(NodeDof(c.node, e.component)) : 0.0;
         return MakePrescribedMotion(c.node, e.component, value, e.amplitude, e.function);
       }},
  };
  return kinds;
}

// ---- Loads ----

// The table, built on first use (no order of static initialization to depend on).
const std::vector<LoadKind>& LoadTable() {
  static const std::vector<LoadKind> kinds = {
      {"gravity", "g", "m/s2", false,
       [](const LoadEntry& e, int, Model& model) {
         model.AddGravity({e.value, e.function});
       }},
      {"force", "force", "N", true,
       [](const LoadEntry& e, int node, Model& model) {
         model.AddNodalForce({node, e.value, e.function});
       }},
      {"moment", "moment", "N m", true,
       [](const LoadEntry& e, int node, Model& model) {
         model.AddNodalMoment({node, e.value, e.function});
       }},
  };
  return kinds;
}

// ---- Probes ----

std::vector<std::string> Xyz(const ProbeContext&) { return {"x", "y", "z"}; }
int ProbeNode(const ProbeContext& c) { return c.built.probe_node[static_cast<std::size_t>(c.probe)]; }
std::vector<double> Components(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// The table, built on first use (no order of static initialization to depend on).
const std::vector<ProbeKind>& ProbeTable() {
  static const std::vector<ProbeKind> kinds = {
      {"position", ProbeKind::Target::kNode, false, Xyz,
       [](const ProbeContext& c, const ProbeSnapshot& s) { return Components(NodePosition(*s.q, ProbeNode(c))); }},
      {"displacement", ProbeKind::Target::kNode, false, Xyz,
       [](const ProbeContext& c, const ProbeSnapshot& s) {
         const int node = ProbeNode(c);
         return Components(NodePosition(*s.q, node) - NodePosition(c.built.model.reference(), node));
       }},
      {"rotation", ProbeKind::Target::kNode, false, Xyz,
       [](const ProbeContext& c, const ProbeSnapshot& s) {
         return Components(NodeRotation(*s.q, c.built.model.reference(), ProbeNode(c)));
       }},
      {"velocity", ProbeKind::Target::kNode, true, Xyz,
       [](const ProbeContext& c, const ProbeSnapshot& s) {
         return Components(s.v->segment<3>(NodeDof(ProbeNode(c), kPosition)));
       }},
      {"reaction", ProbeKind::Target::kJoint, false,
       [](const ProbeContext& c) {
         // One column per equation of the joint's constraint.
         const int constraint = c.built.probe_constraint[static_cast<std::size_t>(c.probe)];
         std::vector<std::string> suffixes;
         for (int i = 0; i < c.built.model.constraints()[static_cast<std::size_t>(constraint)]->size(); ++i) {
           suffixes.push_back(std::to_string(i));
         }
         return suffixes;
       },
       [](const ProbeContext& c, const ProbeSnapshot& s) {
         const int constraint = c.built.probe_constraint[static_cast<std::size_t>(c.probe)];
         const int size = c.built.model.constraints()[static_cast<std::size_t>(constraint)]->size();
         const Eigen::VectorXd lambda = s.lambda->segment(c.assembly.constraint_offset(constraint), size);
         return std::vector<double>(lambda.data(), lambda.data() + lambda.size());
       }},
      {"energy", ProbeKind::Target::kNone, false,
       [](const ProbeContext&) {
         return std::vector<std::string>{"kinetic", "potential", "elastic", "total"};
       },
       [](const ProbeContext& c, const ProbeSnapshot& s) {
         const double potential = c.assembly.GravityPotential(s.at, *s.q);
         const double elastic = c.assembly.StrainEnergy(*s.q);
         return std::vector<double>{s.kinetic, potential, elastic, s.kinetic + potential + elastic};
       }},
  };
  return kinds;
}

// ---- Analyses ----

const std::vector<std::string_view> kStaticKeys = {"load_steps",  "min_step_fraction", "max_iterations", "max_steps",
                                                   "max_seconds", "tolerance",         "time",           "line_search"};

StaticSettings ReadStaticSettings(const ObjectReader& r) {
  StaticSettings s;
  s.load_steps = r.Integer("load_steps", s.load_steps);
  s.min_step_fraction = r.Number("min_step_fraction", "-", s.min_step_fraction);
  s.max_iterations = r.Integer("max_iterations", s.max_iterations);
  s.max_steps = r.Long("max_steps", s.max_steps);
  s.max_seconds = r.Number("max_seconds", "s", s.max_seconds);
  s.tolerance = r.Number("tolerance", "-", s.tolerance);
  s.time = r.Number("time", "s", s.time);
  s.line_search = r.Boolean("line_search", s.line_search);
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

Analysis ReadStatic(const json& j, const std::string& path) {
  std::vector<std::string_view> keys = {"type"};
  keys.insert(keys.end(), kStaticKeys.begin(), kStaticKeys.end());
  Analysis a;
  a.type = AnalysisType::kStatic;
  a.statics = ReadStaticSettings(ObjectReader(j, path, keys));
  return a;
}

Analysis ReadDynamic(const json& j, const std::string& path) {
  Analysis a;
  a.type = AnalysisType::kDynamic;
  // The integrator decides which settings are allowed.
  a.integrator = ParseIntegrator(json_io::PeekChoice(j, path, "integrator", NamesOf(kIntegratorNames)));
  const bool ida = a.integrator == Integrator::kIda;
  std::vector<std::string_view> keys = {"type",        "integrator", "t0",   "t_end",         "output_dt",
                                        "max_seconds", "max_steps",  "rtol", "max_iterations"};
  if (ida) {
    keys.insert(keys.end(), {"atol", "atol_position", "atol_slope", "atol_velocity", "atol_multiplier", "max_step",
                             "min_step", "max_order", "delta_cj", "linear_solver", "dense_threshold",
                             "output_every_step", "slope_rate_error_test"});
  } else {
    keys.insert(keys.end(), {"dt", "rho_inf", "alpha", "beta", "gamma", "newton", "halve_on_failure", "max_halvings"});
  }
  const ObjectReader r(j, path, keys);
  DynamicSettings& d = a.dynamic;
  d.t0 = r.Number("t0", "s", 0.0);
  d.t_end = r.Number("t_end", "s");
  d.output_dt = r.Number("output_dt", "s");
  d.max_seconds = r.Number("max_seconds", "s", d.max_seconds);
  d.max_steps = r.Long("max_steps", d.max_steps);
  if (ida) {
    IdaSettings& s = a.ida;
    const double derived = std::numeric_limits<double>::quiet_NaN();
    s.rtol = r.Number("rtol", "-", s.rtol);
    s.atol = r.Number("atol", "-", derived);
    s.atol_position = r.Number("atol_position", "m", derived);
    s.atol_slope = r.Number("atol_slope", "-", derived);
    s.atol_velocity = r.Number("atol_velocity", "m/s", derived);
    s.atol_multiplier = r.Number("atol_multiplier", "N", derived);
    s.max_step = r.Number("max_step", "s", s.max_step);
    s.min_step = r.Number("min_step", "s", s.min_step);
    s.max_order = r.Integer("max_order", s.max_order);
    s.max_iterations = r.Integer("max_iterations", s.max_iterations);
    s.delta_cj = r.Number("delta_cj", "-", s.delta_cj);
    s.linear_solver = ParseIdaLinearSolver(r.Choice("linear_solver", NamesOf(kIdaLinearSolverNames), "auto"));
    s.dense_threshold = r.Integer("dense_threshold", s.dense_threshold);
    s.output_every_step = r.Boolean("output_every_step", s.output_every_step);
    s.slope_rate_error_test = r.Boolean("slope_rate_error_test", s.slope_rate_error_test);
  } else {
    GeneralizedAlphaSettings& s = a.alpha;
    s.scheme = SchemeOf(a.integrator);
    s.dt = r.Number("dt", "s", s.dt);
    s.rho_inf = r.Number("rho_inf", "-", s.rho_inf);
    s.alpha = r.Number("alpha", "-", s.alpha);
    s.beta = r.Number("beta", "-", s.beta);
    s.gamma = r.Number("gamma", "-", s.gamma);
    s.rtol = r.Number("rtol", "-", s.rtol);
    s.max_iterations = r.Integer("max_iterations", s.max_iterations);
    s.newton = ParseNewtonUpdate(r.Choice("newton", NamesOf(kNewtonUpdateNames), std::string(ToString(s.newton))));
    s.halve_on_failure = r.Boolean("halve_on_failure", s.halve_on_failure);
    s.max_halvings = r.Integer("max_halvings", s.max_halvings);
  }
  return a;
}

Analysis ReadModal(const json& j, const std::string& path) {
  const ObjectReader r(j, path,
                       {"type", "modes", "solver", "dense_max_dofs", "shift", "tolerance", "max_iterations",
                        "rigid_threshold", "prestress"});
  Analysis a;
  a.type = AnalysisType::kModal;
  ModalSettings& m = a.modal;
  m.modes = r.Integer("modes", m.modes);
  m.solver = ParseModalSolver(r.Choice("solver", NamesOf(kModalSolverNames), "auto"));
  m.dense_max_dofs = r.Integer("dense_max_dofs", m.dense_max_dofs);
  m.shift = r.Number("shift", "rad2/s2", m.shift);
  m.tolerance = r.Number("tolerance", "-", m.tolerance);
  m.max_iterations = r.Integer("max_iterations", m.max_iterations);
  m.rigid_threshold = r.Number("rigid_threshold", "-", m.rigid_threshold);
  if (r.Has("prestress")) {
    a.prestress = true;
    a.statics = ReadStaticSettings(ObjectReader(r.Required("prestress", ""), r.Path("prestress"), kStaticKeys));
  }
  return a;
}

void WriteDynamic(const Analysis& a, ojson& j) {
  j["integrator"] = std::string(ToString(a.integrator));
  j["t0"] = a.dynamic.t0;
  j["t_end"] = a.dynamic.t_end;
  j["output_dt"] = a.dynamic.output_dt;
  if (std::isfinite(a.dynamic.max_seconds)) j["max_seconds"] = a.dynamic.max_seconds;
  j["max_steps"] = a.dynamic.max_steps;
  if (a.integrator == Integrator::kIda) {
    const IdaSettings& s = a.ida;
    j["rtol"] = s.rtol;
    // Derived tolerances (NaN) are omitted.
    const std::pair<const char*, double> atols[] = {{"atol", s.atol},
                                                    {"atol_position", s.atol_position},
                                                    {"atol_slope", s.atol_slope},
                                                    {"atol_velocity", s.atol_velocity},
                                                    {"atol_multiplier", s.atol_multiplier}};
    for (const auto& [key, value] : atols) {
      if (std::isfinite(value)) j[key] = value;
    }
    j["max_step"] = s.max_step;
    j["min_step"] = s.min_step;
    j["max_order"] = s.max_order;
    j["max_iterations"] = s.max_iterations;
    j["delta_cj"] = s.delta_cj;
    j["linear_solver"] = std::string(ToString(s.linear_solver));
    j["dense_threshold"] = s.dense_threshold;
    j["output_every_step"] = s.output_every_step;
    j["slope_rate_error_test"] = s.slope_rate_error_test;
  } else {
    const GeneralizedAlphaSettings& s = a.alpha;
    j["dt"] = s.dt;
    j["rho_inf"] = s.rho_inf;
    j["alpha"] = s.alpha;
    j["beta"] = s.beta;
    j["gamma"] = s.gamma;
    j["rtol"] = s.rtol;
    j["max_iterations"] = s.max_iterations;
    j["newton"] = std::string(ToString(s.newton));
    j["halve_on_failure"] = s.halve_on_failure;
    j["max_halvings"] = s.max_halvings;
  }
}

void WriteModal(const Analysis& a, ojson& j) {
  const ModalSettings& m = a.modal;
  j["modes"] = m.modes;
  j["solver"] = std::string(ToString(m.solver));
  j["dense_max_dofs"] = m.dense_max_dofs;
  j["shift"] = m.shift;
  j["tolerance"] = m.tolerance;
  j["max_iterations"] = m.max_iterations;
  j["rigid_threshold"] = m.rigid_threshold;
  if (a.prestress) {
    ojson p = ojson::object();
    WriteStaticSettings(a.statics, p);
    j["prestress"] = p;
  }
}

// The table, built on first use (no order of static initialization to depend on).
const std::vector<AnalysisKind>& AnalysisTable() {
  static const std::vector<AnalysisKind> kinds = {
      {ToString(AnalysisType::kStatic), AnalysisType::kStatic, ReadStatic,
       [](const Analysis& a, ojson& j) { WriteStaticSettings(a.statics, j); }},
      {ToString(AnalysisType::kDynamic), AnalysisType::kDynamic, ReadDynamic, WriteDynamic},
      {ToString(AnalysisType::kModal), AnalysisType::kModal, ReadModal, WriteModal},
  };
  return kinds;
}

}  // namespace

TimeFunction ReadTimeFunction(const ObjectReader& parent, std::string_view key) {
  if (!parent.Has(key)) return TimeFunction::Constant();
  const std::string path = parent.Path(key);
  const json& j = parent.Required(key, "a time function");
  if (!j.is_object()) FailType(path, j, "an object with \"type\": one of " + JoinNames(KindNames(TimeFunctionTable())));
  const TimeFunctionKind& kind =
      *FindKind(TimeFunctionTable(), json_io::PeekChoice(j, path, "type", KindNames(TimeFunctionTable())));
  std::vector<std::string_view> keys = {"type"};
  keys.insert(keys.end(), kind.keys.begin(), kind.keys.end());
  const ObjectReader r(j, path, keys);
  TimeFunction f;
  Prefixed(path, [&]() {
    f = kind.read(r);
    Validate(f);
  });
  return f;
}

ojson WriteTimeFunction(const TimeFunction& f) {
  for (const TimeFunctionKind& kind : TimeFunctionTable()) {
    if (kind.kind != f.kind) continue;
    ojson j = {{"type", std::string(kind.name)}};
    kind.write(f, j);
    return j;
  }
  return {{"type", "constant"}};
}

const std::vector<TimeFunctionKind>& TimeFunctionKinds() { return TimeFunctionTable(); }
const std::vector<JointKind>& JointKinds() { return JointTable(); }
const std::vector<LoadKind>& LoadKinds() { return LoadTable(); }
const std::vector<ProbeKind>& ProbeKinds() { return ProbeTable(); }
const std::vector<AnalysisKind>& AnalysisKinds() { return AnalysisTable(); }

std::vector<std::string> ProbeColumns(const ModelFile& file, const ProbeContext& c) {
  const ProbeEntry& probe = file.outputs.probes[static_cast<std::size_t>(c.probe)];
  const std::string name = ProbeName(probe, c.probe);
  std::vector<std::string> columns;
  for (const std::string& suffix : FindKind(ProbeTable(), probe.kind)->suffixes(c))
    columns.push_back(name + "_" + suffix);
  return columns;
}

std::vector<double> ProbeValues(const ModelFile& file, const ProbeContext& c, const ProbeSnapshot& s) {
  return FindKind(ProbeTable(), file.outputs.probes[static_cast<std::size_t>(c.probe)].kind)->values(c, s);
}

}  // namespace ancf
