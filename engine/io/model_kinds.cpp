// The registered kinds of model files (see model_kinds.hpp): one table entry a kind.
#include "engine/io/model_kinds.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "constraints/all.hpp"
#include "constraints/force_elements.hpp"
#include "engine/base/errors.hpp"
#include "engine/base/format.hpp"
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

void ReadPointAxis(const ObjectReader& r, JointEntry& e) {
  ReadPoint(r, e);
  e.axis = r.Vector("axis", "-");
}
void WritePointAxis(const JointEntry& e, ojson& j) {
  WritePoint(e, j);
  j["axis"] = Values(e.axis);
}

// A drive (key: "angle" [rad] or "distance" [m]) as a time function, when given.
void ReadDrive(const ObjectReader& r, JointEntry& e, std::string_view key) {
  if (!r.Has(key)) return;
  e.driven = true;
  e.drive = ReadTimeFunction(r, key);
}
void WriteDrive(const JointEntry& e, ojson& j, const char* key) {
  if (e.driven) j[key] = WriteTimeFunction(e.drive);
}

// A joint between bodies (constraints/joints.hpp) from an entry.
std::unique_ptr<Constraint> BuildJoint(JointType type, const JointEntry& e, const JointContext& c) {
  JointSpec spec;
  spec.type = type;
  spec.node = c.Node();
  spec.to = c.Other();
  spec.point = type == JointType::kDistance && !e.has_point && c.other >= 0 ? NodePosition(c.model.reference(), c.other)
                                                                            : PointOf(e, c);
  spec.axis = e.axis;
  spec.axis2 = e.axis2;
  spec.length = e.length;
  spec.driven = e.driven;
  spec.drive = e.drive;
  return MakeJoint(spec);
}

// A spherical or revolute joint to the ground at the node itself: the support kinds of format
// version 1 (pin the node's position; keep one of its gradients along the axis), which are the
// same equations on fewer coordinates.
bool AtTheNode(const JointEntry& e, const JointContext& c) {
  return c.other < 0 && !e.driven && (!e.has_point || e.point == NodePosition(c.model.reference(), c.node));
}

bool AxisAlongAGradient(const Vec3& axis, const JointContext& c) {
  const Vec12 q0 = c.model.node_reference(c.node);
  if (!axis.allFinite() || axis.norm() == 0.0) return false;
  const Vec3 n = axis.normalized();
  for (int k = 0; k < 3; ++k) {
    const Vec3 g = q0.segment<3>(kSlopeX + 3 * k);
    if (g.cross(n).norm() <= kRevoluteParallelTolerance * g.norm()) return true;
  }
  return false;
}

// The table, built on first use (no order of static initialization to depend on).
const std::vector<JointKind>& JointTable() {
  static const std::vector<JointKind> kinds = {
      {"clamp",
       {},
       Partner::kGround,
       "",
       ReadNothing,
       WriteNothing,
       [](const JointEntry&, const JointContext& c) { return MakeClamp(c.node, c.model.node_reference(c.node)); }},
      {"spherical",
       {"point"},
       Partner::kAny,
       "",
       ReadPoint,
       WritePoint,
       [](const JointEntry& e, const JointContext& c) {
         if (AtTheNode(e, c)) return MakeSphericalToGround(c.node, PointOf(e, c));
         return BuildJoint(JointType::kSpherical, e, c);
       }},
      {"roller",
       {"fix", "point"},
       Partner::kGround,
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
       Partner::kGround,
       "",
       ReadNothing,
       WriteNothing,
       [](const JointEntry&, const JointContext& c) {
         return MakeTorsionLock(c.node, c.model.node_reference(c.node));
       }},
      {"revolute",
       {"axis", "point", "angle"},
       Partner::kAny,
       "",
       [](const ObjectReader& r, JointEntry& e) {
         ReadPointAxis(r, e);
         ReadDrive(r, e, "angle");
       },
       [](const JointEntry& e, ojson& j) {
         WritePointAxis(e, j);
         WriteDrive(e, j, "angle");
       },
       [](const JointEntry& e, const JointContext& c) {
         if (AtTheNode(e, c) && AxisAlongAGradient(e.axis, c)) {
           return MakeRevoluteToGround(c.node, c.model.node_reference(c.node), PointOf(e, c), e.axis);
         }
         return BuildJoint(JointType::kRevolute, e, c);
       }},
      {"cylindrical",
       {"axis", "point"},
       Partner::kAny,
       "",
       ReadPointAxis,
       WritePointAxis,
       [](const JointEntry& e, const JointContext& c) { return BuildJoint(JointType::kCylindrical, e, c); }},
      {"prismatic",
       {"axis", "point", "distance"},
       Partner::kAny,
       "",
       [](const ObjectReader& r, JointEntry& e) {
         ReadPointAxis(r, e);
         ReadDrive(r, e, "distance");
       },
       [](const JointEntry& e, ojson& j) {
         WritePointAxis(e, j);
         WriteDrive(e, j, "distance");
       },
       [](const JointEntry& e, const JointContext& c) { return BuildJoint(JointType::kPrismatic, e, c); }},
      {"universal",
       {"axis", "axis2", "point"},
       Partner::kAny,
       "",
       [](const ObjectReader& r, JointEntry& e) {
         ReadPointAxis(r, e);
         e.axis2 = r.Vector("axis2", "-");
       },
       [](const JointEntry& e, ojson& j) {
         WritePointAxis(e, j);
         j["axis2"] = Values(e.axis2);
       },
       [](const JointEntry& e, const JointContext& c) { return BuildJoint(JointType::kUniversal, e, c); }},
      {"fixed",
       {"point"},
       Partner::kAny,
       "",
       ReadPoint,
       WritePoint,
       [](const JointEntry& e, const JointContext& c) { return BuildJoint(JointType::kFixed, e, c); }},
      {"distance",
       {"point", "length"},
       Partner::kAny,
       "",
       [](const ObjectReader& r, JointEntry& e) {
         ReadPoint(r, e);
         e.length = r.Number("length", "m", -1.0);
         if (r.Has("length") && !(e.length > 0.0)) Fail(r.Path("length"), FormatNumber(e.length) + " m: must be > 0");
       },
       [](const JointEntry& e, ojson& j) {
         WritePoint(e, j);
         if (e.length > 0.0) j["length"] = e.length;
       },
       [](const JointEntry& e, const JointContext& c) { return BuildJoint(JointType::kDistance, e, c); }},
      {"node-spherical",
       {},
       Partner::kBody,
       "spherical",
       ReadNothing,
       WriteNothing,
       [](const JointEntry&, const JointContext& c) { return MakeNodeSpherical(c.node, c.other); }},
      {"weld",
       {},
       Partner::kBody,
       "clamp",
       ReadNothing,
       WriteNothing,
       [](const JointEntry&, const JointContext& c) { return MakeNodeWeld(c.node, c.other); }},
      {"prescribed",
       {"component", "value", "amplitude", "function"},
       Partner::kGround,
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

void ReadValue(const ObjectReader& r, LoadEntry& e, const char* key, const char* unit) {
  e.value = r.Vector(key, unit);
  e.function = ReadTimeFunction(r, "function");
}
void WriteValue(const LoadEntry& e, ojson& j, const char* key) {
  j[key] = Values(e.value);
  if (e.function.kind != TimeFunction::Kind::kConstant) j["function"] = WriteTimeFunction(e.function);
}

void ReadRates(const ObjectReader& r, LoadEntry& e, const char* stiffness_unit, const char* damping_unit) {
  e.stiffness = r.Number("stiffness", stiffness_unit, 0.0);
  e.damping = r.Number("damping", damping_unit, 0.0);
}
void WriteRates(const LoadEntry& e, ojson& j) {
  j["stiffness"] = e.stiffness;
  j["damping"] = e.damping;
}

// The table, built on first use (no order of static initialization to depend on).
const std::vector<LoadKind>& LoadTable() {
  static const std::vector<LoadKind> kinds = {
      {"gravity",
       {"g", "function"},
       false,
       false,
       [](const ObjectReader& r, LoadEntry& e) { ReadValue(r, e, "g", "m/s2"); },
       [](const LoadEntry& e, ojson& j) { WriteValue(e, j, "g"); },
       [](const LoadEntry& e, const LoadContext&, Model& model) {
         model.AddGravity({e.value, e.function});
       }},
      {"force",
       {"node", "force", "function"},
       true,
       false,
       [](const ObjectReader& r, LoadEntry& e) { ReadValue(r, e, "force", "N"); },
       [](const LoadEntry& e, ojson& j) { WriteValue(e, j, "force"); },
       [](const LoadEntry& e, const LoadContext& c, Model& model) {
         model.AddNodalForce({c.sides.node, e.value, e.function});
       }},
      {"moment",
       {"node", "moment", "function"},
       true,
       false,
       [](const ObjectReader& r, LoadEntry& e) { ReadValue(r, e, "moment", "N m"); },
       [](const LoadEntry& e, ojson& j) { WriteValue(e, j, "moment"); },
       [](const LoadEntry& e, const LoadContext& c, Model& model) {
         model.AddNodalMoment({c.sides.node, e.value, e.function});
       }},
      {"point-mass",
       {"node", "mass"},
       true,
       false,
       [](const ObjectReader& r, LoadEntry& e) {
         e.mass = r.Number("mass", "kg");
         if (!(e.mass > 0.0) || !std::isfinite(e.mass)) Fail(r.Path("mass"), FormatNumber(e.mass) + " kg: must be > 0");
       },
       [](const LoadEntry& e, ojson& j) { j["mass"] = e.mass; },
       [](const LoadEntry& e, const LoadContext& c, Model& model) { model.AddPointMass(c.sides.node, e.mass); }},
      {"spring-damper",
       {"node", "to", "point", "point2", "stiffness", "damping", "length"},
       true,
       true,
       [](const ObjectReader& r, LoadEntry& e) {
         e.has_point = r.Has("point");
         e.has_point2 = r.Has("point2");
         e.point = r.Vector("point", "m", Vec3::Zero());
         e.point2 = r.Vector("point2", "m", Vec3::Zero());
         ReadRates(r, e, "N/m", "N s/m");
         e.length = r.Number("length", "m", -1.0);
         if (r.Has("length") && !(e.length > 0.0)) Fail(r.Path("length"), FormatNumber(e.length) + " m: must be > 0");
       },
       [](const LoadEntry& e, ojson& j) {
         if (e.has_point) j["point"] = Values(e.point);
         if (e.has_point2) j["point2"] = Values(e.point2);
         WriteRates(e, j);
         if (e.length > 0.0) j["length"] = e.length;
       },
       [](const LoadEntry& e, const LoadContext& c, Model& model) {
         // Default points: each side's node (the ground side has none: point2 is then required).
         const Eigen::VectorXd& q0 = model.reference();
         SpringDamperSpec spec;
         spec.node = c.sides.Node();
         spec.to = c.sides.Other();
         spec.point = e.has_point ? e.point : NodePosition(q0, c.sides.node);
         if (!e.has_point2 && c.sides.other < 0) {
           throw InvalidParameter("point2", "spring-damper to ground: give point2, the spring's ground point [m]");
         }
         spec.point2 = e.has_point2 ? e.point2 : NodePosition(q0, c.sides.other);
         spec.stiffness = e.stiffness;
         spec.damping = e.damping;
         spec.length = e.length;
         model.AddForceElement(MakeSpringDamper(spec));
       }},
      {"rotational-spring-damper",
       {"joint", "stiffness", "damping"},
       false,
       false,
       [](const ObjectReader& r, LoadEntry& e) {
         e.joint = r.String("joint");
         ReadRates(r, e, "N m/rad", "N m s/rad");
       },
       [](const LoadEntry& e, ojson& j) {
         j["joint"] = e.joint;
         WriteRates(e, j);
       },
       [](const LoadEntry& e, const LoadContext& c, Model& model) {
         RotationalSpringDamperSpec spec;
         spec.node = c.sides.Node();
         spec.to = c.sides.Other();
         spec.axis = c.joint->axis;
         spec.stiffness = e.stiffness;
         spec.damping = e.damping;
         model.AddForceElement(MakeRotationalSpringDamper(spec));
       }},
      {"distributed-force",
       {"body", "force", "range", "follower", "function"},
       false,
       false,
       [](const ObjectReader& r, LoadEntry& e) {
         e.body = r.String("body");
         ReadValue(r, e, "force", "N/m");
         e.follower = r.Boolean("follower", false);
         if (r.Has("range")) {
           const std::vector<double> range = r.Numbers("range", "m");
           if (range.size() != 2) {
             Fail(r.Path("range"),
                  "an array of " + std::to_string(range.size()) + " numbers, expected 2: [s0, s1] [m] of arc length");
           }
           e.s0 = range[0];
           e.s1 = range[1];
         }
       },
       [](const LoadEntry& e, ojson& j) {
         j["body"] = e.body;
         WriteValue(e, j, "force");
         j["follower"] = e.follower;
         if (e.s1 >= 0.0) j["range"] = {e.s0, e.s1};
       },
       [](const LoadEntry& e, const LoadContext&, Model& model) {
         int body = -1;
         for (std::size_t b = 0; b < model.bodies().size(); ++b) {
           if (model.bodies()[b].name == e.body) body = static_cast<int>(b);
         }
         model.AddDistributedForce({body, e.value, e.follower, e.s0, e.s1, e.function});
       }},
      {"torque",
       {"node", "to", "axis", "torque", "function"},
       true,
       true,
       [](const ObjectReader& r, LoadEntry& e) {
         e.axis = r.Vector("axis", "-");
         e.torque = r.Number("torque", "N m");
         e.function = ReadTimeFunction(r, "function");
       },
       [](const LoadEntry& e, ojson& j) {
         j["axis"] = Values(e.axis);
         j["torque"] = e.torque;
         if (e.function.kind != TimeFunction::Kind::kConstant) j["function"] = WriteTimeFunction(e.function);
       },
       [](const LoadEntry& e, const LoadContext& c, Model& model) {
         model.AddForceElement(MakeTorque({c.sides.Node(), c.sides.Other(), e.axis, e.torque, e.function}));
       }},
  };
  return kinds;
}

// ---- Probes ----

std::vector<std::string> Xyz(const ProbeContext&) { return {"x", "y", "z"}; }
int ProbeNode(const ProbeContext& c) { return c.built.probe_node[static_cast<std::size_t>(c.probe)]; }
const BuiltJoint& ProbeJoint(const ProbeContext& c) {
  return c.built.joints[static_cast<std::size_t>(c.built.probe_joint[static_cast<std::size_t>(c.probe)])];
}
std::vector<double> Components(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// A side of a built joint for the probes.
JointSide SideOf(const Model& model, int node) {
  JointSide side;
  if (node < 0) return side;
  side.node = node;
  side.q0 = model.node_reference(node);
  return side;
}

// The joint's coordinates x = [node i, node j] at q.
Eigen::VectorXd JointCoordinates(const BuiltJoint& joint, const Eigen::VectorXd& q) {
  Eigen::VectorXd x(joint.other < 0 ? kNodeDofs : 2 * kNodeDofs);
  x.head<kNodeDofs>() = q.segment<kNodeDofs>(NodeDof(joint.node, 0));
  if (joint.other >= 0) x.tail<kNodeDofs>() = q.segment<kNodeDofs>(NodeDof(joint.other, 0));
  return x;
}

// Force [N] and moment [N m] about the joint's point that the joint exerts on its node side:
// Q = -Phi_q^T lambda on the node's coordinates [r, X_1, X_2, X_3], F = Q_r and
// M = sum_k X_k x Q_k + (r - p) x Q_r with p the joint's point as carried by the node.
std::array<Vec3, 2> JointReaction(const ProbeContext& c, const ProbeSnapshot& s) {
  const BuiltJoint& joint = ProbeJoint(c);
  const Constraint& con = *c.built.model.constraints()[static_cast<std::size_t>(joint.constraint)];
  const auto nd = static_cast<Eigen::Index>(con.dofs().size());
  Eigen::VectorXd x(nd);
  for (Eigen::Index k = 0; k < nd; ++k) x(k) = (*s.q)(con.dofs()[static_cast<std::size_t>(k)]);
  Eigen::MatrixXd G(con.size(), nd);
  con.CalcJacobian(x, s.at, G);
  const Eigen::VectorXd Q =
      -G.transpose() * s.lambda->segment(c.assembly.constraint_offset(joint.constraint), con.size());
  Vec12 Qn = Vec12::Zero();
  for (Eigen::Index k = 0; k < nd; ++k) {
    const int dof = con.dofs()[static_cast<std::size_t>(k)];
    if (dof / kNodeDofs == joint.node) Qn(dof % kNodeDofs) += Q(k);
  }
  const Vec12 qn = s.q->segment<kNodeDofs>(NodeDof(joint.node, 0));
  const Vec3 p = MarkerPoint(SideOf(c.built.model, joint.node), joint.point, 0).Value(qn);
  Vec3 M = (qn.head<3>() - p).cross(Qn.head<3>());
  for (int k = 1; k < 4; ++k) M += qn.segment<3>(3 * k).cross(Qn.segment<3>(3 * k));
  return {Vec3(Qn.head<3>()), M};
}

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
       [](const ProbeContext&) { return std::vector<std::string>{"fx", "fy", "fz", "mx", "my", "mz"}; },
       [](const ProbeContext& c, const ProbeSnapshot& s) {
         const std::array<Vec3, 2> fm = JointReaction(c, s);
         return std::vector<double>{fm[0].x(), fm[0].y(), fm[0].z(), fm[1].x(), fm[1].y(), fm[1].z()};
       }},
      {"multipliers", ProbeKind::Target::kJoint, false,
       [](const ProbeContext& c) {
         // One column per equation of the joint's constraint.
         const int constraint = ProbeJoint(c).constraint;
         std::vector<std::string> suffixes;
         for (int i = 0; i < c.built.model.constraints()[static_cast<std::size_t>(constraint)]->size(); ++i) {
           suffixes.push_back(std::to_string(i));
         }
         return suffixes;
       },
       [](const ProbeContext& c, const ProbeSnapshot& s) {
         const int constraint = ProbeJoint(c).constraint;
         const int size = c.built.model.constraints()[static_cast<std::size_t>(constraint)]->size();
         const Eigen::VectorXd lambda = s.lambda->segment(c.assembly.constraint_offset(constraint), size);
         return std::vector<double>(lambda.data(), lambda.data() + lambda.size());
       }},
      {"angle", ProbeKind::Target::kJoint, false, [](const ProbeContext&) { return std::vector<std::string>{"rad"}; },
       [](const ProbeContext& c, const ProbeSnapshot& s) {
         const BuiltJoint& joint = ProbeJoint(c);
         const RelativeAngle angle(SideOf(c.built.model, joint.node), SideOf(c.built.model, joint.other), joint.axis);
         return std::vector<double>{angle.Value(JointCoordinates(joint, *s.q))};
       }},
      {"driver", ProbeKind::Target::kJoint, false,
       [](const ProbeContext& c) {
         return std::vector<std::string>{ProbeJoint(c).kind == "revolute" ? "torque" : "force"};
       },
       [](const ProbeContext& c, const ProbeSnapshot& s) {
         // The reaction's component along the drive's axis: about the axis as node carries it
         // (revolute), along the axis as to carries it (prismatic).
         const BuiltJoint& joint = ProbeJoint(c);
         const std::array<Vec3, 2> fm = JointReaction(c, s);
         const bool revolute = joint.kind == "revolute";
         const int side = revolute ? joint.node : joint.other;
         const Vec3 a = side < 0 ? joint.axis.normalized()
                                 : MarkerDirection(SideOf(c.built.model, side), joint.axis.normalized(), 0)
                                       .Value(s.q->segment<kNodeDofs>(NodeDof(side, 0)))
                                       .normalized();
         return std::vector<double>{a.dot(revolute ? fm[1] : fm[0])};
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

// The keys every analysis type has: how the start is treated.
const std::vector<std::string_view> kStartKeys = {"assemble", "redundant"};

void ReadStart(const ObjectReader& r, Analysis& a) {
  a.assemble = r.Boolean("assemble", a.assemble);
  a.redundant = ValueNamed(kRedundantNames, r.Choice("redundant", NamesOf(kRedundantNames), "remove"), "redundant");
}

void WriteStart(const Analysis& a, ojson& j) {
  j["assemble"] = a.assemble;
  j["redundant"] = std::string(ToString(a.redundant));
}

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
  keys.insert(keys.end(), kStartKeys.begin(), kStartKeys.end());
  Analysis a;
  a.type = AnalysisType::kStatic;
  const ObjectReader r(j, path, keys);
  a.statics = ReadStaticSettings(r);
  ReadStart(r, a);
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
  keys.insert(keys.end(), kStartKeys.begin(), kStartKeys.end());
  const ObjectReader r(j, path, keys);
  ReadStart(r, a);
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
                        "rigid_threshold", "prestress", "assemble", "redundant"});
  Analysis a;
  a.type = AnalysisType::kModal;
  ReadStart(r, a);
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
       [](const Analysis& a, ojson& j) {
         WriteStaticSettings(a.statics, j);
         WriteStart(a, j);
       }},
      {ToString(AnalysisType::kDynamic), AnalysisType::kDynamic, ReadDynamic,
       [](const Analysis& a, ojson& j) {
         WriteDynamic(a, j);
         WriteStart(a, j);
       }},
      {ToString(AnalysisType::kModal), AnalysisType::kModal, ReadModal,
       [](const Analysis& a, ojson& j) {
         WriteModal(a, j);
         WriteStart(a, j);
       }},
  };
  return kinds;
}

}  // namespace

JointSide JointContext::Node() const {
  return {node, model.node_reference(node), node_name, !model.IsRigidBodyNode(node)};
}
JointSide JointContext::Other() const {
  if (other < 0) return {};
  return {other, model.node_reference(other), other_name, !model.IsRigidBodyNode(other)};
}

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
