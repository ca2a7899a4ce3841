// Model building (tapered-beam builder) and validation.
#include "engine/model/model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "engine/base/errors.hpp"
#include "engine/base/format.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

// Directions shorter than this are taken as zero [-].
constexpr double kMinDirectionNorm = 1e-12;
// y_axis is parallel to the axis when its part perpendicular to it is shorter than this,
// relative to its length [-].
constexpr double kParallelLimit = 1e-6;
// An arc's normal is perpendicular to the axis when their unit vectors' dot product is below
// this [-] (normals written with 7 digits pass).
constexpr double kPerpendicularLimit = 1e-6;
// Upper bound on elements per beam (about 1 GB of precomputed element data).
constexpr int kMaxElementsPerBeam = 100000;

// v / |v|; InvalidParameter(key) unless v is finite and nonzero.
Vec3 Direction(const Vec3& v, const std::string& key) {
  if (!v.allFinite() || !(v.norm() > kMinDirectionNorm)) {
    throw InvalidParameter(key, key + " = " + FormatVector(v) + ": must be a nonzero finite direction");
  }
  return v.normalized();
}

// The spec with unit directions, its section's y axis at the start and its nodes;
// InvalidParameter on a bad value.
struct CheckedSpec {
  TaperedBeamSpec spec;
  Vec3 y;
  ShapeNodes nodes;
};

CheckedSpec CheckFields(const TaperedBeamSpec& spec_in) {
  TaperedBeamSpec spec = spec_in;
  const BeamShape::Kind kind = spec.shape.kind;
  RequireCount(spec.elements >= 1 && spec.elements <= kMaxElementsPerBeam, "elements", spec.elements,
               "in [1, " + std::to_string(kMaxElementsPerBeam) + "]");
  if (kind == BeamShape::Kind::kArc) {
    // An arc's length follows from its radius and angle.
    const BeamShape& a = spec.shape;
    RequireParameter(a.radius > 0.0, "shape.radius", a.radius, "m", "> 0");
    RequireParameter(a.angle > 0.0 && a.angle <= 2.0 * std::numbers::pi * (1.0 + kClosedArcTolerance), "shape.angle",
                     a.angle, "rad", "in (0, 2 pi]");
    spec.length = a.radius * a.angle;
  }
  if (kind != BeamShape::Kind::kNodes) {
    RequireParameter(spec.length > 0.0, "length", spec.length, "m", "> 0");
    if (!spec.start.allFinite())
      throw InvalidParameter("start", "start = " + FormatVector(spec.start) + " m: must be finite");
    spec.axis = Direction(spec.axis, "axis");
  }
  WithinObject("section", [&]() { ancf::Validate(spec.section); });
  ancf::Validate(spec.material);
  ancf::Validate(spec.quadrature);
  spec.y_axis = Direction(spec.y_axis, "y_axis");
  Vec3 y = spec.y_axis;
  if (kind != BeamShape::Kind::kNodes) {
    // Section frame: the axis, y made perpendicular to it.
    y -= y.dot(spec.axis) * spec.axis;
    if (y.norm() < kParallelLimit) {
      throw InvalidParameter("y_axis", "y_axis = " + FormatVector(spec_in.y_axis) +
                                           " is parallel to axis = " + FormatVector(spec_in.axis) + ": must not be");
    }
    y.normalize();
  }
  if (kind == BeamShape::Kind::kArc) {
    BeamShape& a = spec.shape;
    const Vec3 given = a.normal;
    a.normal = Direction(a.normal, "shape.normal");
    if (std::abs(a.normal.dot(spec.axis)) > kPerpendicularLimit) {
      throw InvalidParameter("shape.normal", "shape.normal = " + FormatVector(given) +
                                                 " is not perpendicular to axis = " + FormatVector(spec_in.axis) +
                                                 ": the arc bends about a normal of its tangent");
    }
  }
  ShapeNodes nodes = DiscretizeShape(spec.shape, spec.start, spec.axis, y, spec.length, spec.elements, spec.section);
  if (kind == BeamShape::Kind::kNodes) {
    // A curve's start, axis and length are those of its points.
    spec.start = nodes.positions.front();
    spec.axis = nodes.frames.front().col(0);
    y = nodes.frames.front().col(1);
    spec.length = nodes.arc.back();
  }
  return {spec, y, std::move(nodes)};
}

// CheckFields with the beam's name in front of every message ("beam 'x' length = ...").
CheckedSpec Check(const TaperedBeamSpec& spec) {
  try {
    return CheckFields(spec);
  } catch (const InvalidParameter& e) {
    throw InvalidParameter(e.key(), "beam '" + spec.name + "' " + e.what());
  }
}

// f valid, with what (the load) and "time function" in front of its message.
void ValidateFunction(const TimeFunction& f, const std::string& what) {
  try {
    ancf::Validate(f);
  } catch (const InvalidParameter& e) {
    throw InvalidParameter("function." + e.key(), what + " time function: " + e.what());
  }
}

}  // namespace

void Validate(const TaperedBeamSpec& spec) { Check(spec); }

int Model::AddTaperedBeam(const TaperedBeamSpec& spec_in) {
  const auto [spec, y, shape] = Check(spec_in);

  Body body;
  body.name = spec.name;
  body.spec = spec;
  body.frame.col(0) = spec.axis;
  body.frame.col(1) = y;
  body.frame.col(2) = spec.axis.cross(y);
  body.arc = shape.arc;
  body.closed = shape.closed;

  // Nodes: the shape's positions, its local frames as gradients.
  const int first = num_nodes();
  const int n_nodes = static_cast<int>(shape.positions.size());
  reference_.conservativeResize(reference_.size() + kNodeDofs * n_nodes);
  for (int i = 0; i < n_nodes; ++i) {
    const int node = first + i;
    const Mat3& frame = shape.frames[static_cast<std::size_t>(i)];
    reference_.segment<3>(NodeDof(node, kPosition)) = shape.positions[static_cast<std::size_t>(i)];
    reference_.segment<3>(NodeDof(node, kSlopeX)) = frame.col(0);
    reference_.segment<3>(NodeDof(node, kSlopeY)) = frame.col(1);
    reference_.segment<3>(NodeDof(node, kSlopeZ)) = frame.col(2);
    body.nodes.push_back(node);
  }
  // Elements: the linear taper of the beam (over the arc length) evaluated at each element's ends.
  const Section& s = spec.section;
  const bool straight = spec.shape.kind == BeamShape::Kind::kLine;
  for (int i = 0; i < spec.elements; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double x0 = shape.arc[k] / spec.length, x1 = shape.arc[k + 1] / spec.length;
    const Section local{s.a(x0), s.a(x1), s.b(x0), s.b(x1)};
    const int a = first + i, b = first + (i + 1) % n_nodes;
    Vec24 e0;
    e0.head<12>() = node_reference(a);
    e0.tail<12>() = node_reference(b);
    body.elements.push_back(static_cast<int>(elements_.size()));
    // Consecutive elements of equal section that are translations of each other (a uniform
    // straight beam) share the Gauss-point data of the first one (memory and cache traffic).
    const bool same_as_previous =
        i > 0 && elements_.back().element.section() == local && elements_.back().element.IsTranslationOf(e0);
    elements_.push_back(ModelElement{same_as_previous
                                         ? elements_.back().element.Translated(e0)
                                         : BeamElement(e0, local, spec.material, spec.taper, spec.quadrature,
                                                       spec.formulation, straight ? 0.0 : shape.lengths[k]),
                                     static_cast<int>(bodies_.size()),
                                     {a, b}});
  }
  bodies_.push_back(std::move(body));
  return static_cast<int>(bodies_.size()) - 1;
}

int Model::AddRigidBody(const RigidBodySpec& spec) {
  ancf::Validate(spec);
  RigidBody body{spec.name, spec, num_nodes(), RigidBodyFrame(spec)};
  reference_.conservativeResize(reference_.size() + kNodeDofs);
  reference_.segment<3>(NodeDof(body.node, kPosition)) = spec.position;
  reference_.segment<3>(NodeDof(body.node, kSlopeX)) = body.frame.col(0);
  reference_.segment<3>(NodeDof(body.node, kSlopeY)) = body.frame.col(1);
  reference_.segment<3>(NodeDof(body.node, kSlopeZ)) = body.frame.col(2);
  nodal_masses_.push_back({body.node, RigidBodyMassBlock(spec)});
  AddConstraint(MakeRigidity(spec, body.node));
  rigid_bodies_.push_back(std::move(body));
  return static_cast<int>(rigid_bodies_.size()) - 1;
}

void Model::AddPointMass(int node, double mass) {
  NodalMass point{node, Eigen::Matrix4d::Zero()};
  point.J(0, 0) = mass;
  nodal_masses_.push_back(point);
}

int Model::AddConstraint(std::unique_ptr<Constraint> constraint) {
  if (!constraint) throw std::invalid_argument("constraint: must not be null");
  constraints_.push_back(std::move(constraint));
  constraint_labels_.emplace_back();
  return static_cast<int>(constraints_.size()) - 1;
}

void Model::LabelConstraint(int c, std::string label) {
  constraint_labels_.at(static_cast<std::size_t>(c)) = std::move(label);
}

std::string Model::ConstraintName(int c) const {
  const auto i = static_cast<std::size_t>(c);
  const std::string& label = constraint_labels_.at(i);
  return (label.empty() ? "constraint " + std::to_string(c) : label) + " (" + constraints_.at(i)->Describe() + ")";
}

void Model::KeepConstraintRows(int c, std::vector<int> rows) {
  auto& slot = constraints_.at(static_cast<std::size_t>(c));
  slot = SelectRows(std::move(slot), std::move(rows));
}

void Model::AddDistributedForce(const DistributedForce& d) {
  const std::string what = "distributed force";
  if (d.body < 0 || d.body >= static_cast<int>(bodies_.size())) {
    throw InvalidParameter("body", what + " body = " + std::to_string(d.body) + ": must be a beam of the model");
  }
  if (!d.force.allFinite())
    throw InvalidParameter("force", what + " = " + FormatVector(d.force) + " N/m: must be finite");
  const double length = bodies_[static_cast<std::size_t>(d.body)].spec.length;
  const double end = d.s1 < 0.0 ? length : d.s1;
  if (!(d.s0 >= 0.0 && d.s0 < end && end <= length * (1.0 + 1e-12))) {
    throw InvalidParameter("range", what + " range = [" + FormatNumber(d.s0) + ", " + FormatNumber(d.s1) +
                                        "] m: must satisfy 0 <= s0 < s1 <= " + FormatNumber(length) +
                                        " m (the body's length)");
  }
  distributed_.push_back(d);
}

int Model::AddForceElement(std::unique_ptr<ForceElement> element) {
  if (!element) throw std::invalid_argument("force element: must not be null");
  force_elements_.push_back(std::move(element));
  return static_cast<int>(force_elements_.size()) - 1;
}

bool Model::IsRigidBodyNode(int node) const {
  return std::any_of(rigid_bodies_.begin(), rigid_bodies_.end(), [node](const RigidBody& b) { return b.node == node; });
}

double Model::mass() const {
  double m = 0.0;
  for (const ModelElement& e : elements_) m += e.element.mass();
  for (const NodalMass& nodal : nodal_masses_) m += nodal.J(0, 0);
  return m;
}

void Model::Validate() const {
  if (elements_.empty() && rigid_bodies_.empty()) {
    throw std::invalid_argument("model: has no bodies; add at least one beam or rigid body");
  }
  const int n = num_nodes();
  auto check_node = [n](int node, const std::string& what) {
    if (node < 0 || node >= n) {
      throw std::invalid_argument(what + ": node " + std::to_string(node) + " does not exist (the model has nodes 0.." +
                                  std::to_string(n - 1) + ")");
    }
  };
  // Constraints: nodes and coordinates exist, no two alike (same kind and description) on the
  // same coordinates.
  for (std::size_t c = 0; c < constraints_.size(); ++c) {
    const Constraint& con = *constraints_[c];
    const std::string what = ConstraintName(static_cast<int>(c));
    for (int node : con.nodes()) check_node(node, what);
    for (int dof : con.dofs()) {
      if (dof < 0 || dof >= num_dofs())
        throw std::invalid_argument(what + ": coordinate " + std::to_string(dof) + " does not exist");
    }
    for (std::size_t d = 0; d < c; ++d) {
      const Constraint& other = *constraints_[d];
      std::vector<int> a = con.dofs(), b = other.dofs();
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      if (other.kind() == con.kind() && a == b && other.Describe() == con.Describe()) {
        throw std::invalid_argument(what + " duplicates " + ConstraintName(static_cast<int>(d)));
      }
    }
  }
  for (std::size_t i = 0; i < force_elements_.size(); ++i) {
    const ForceElement& f = *force_elements_[i];
    for (int node : f.nodes()) check_node(node, "force element " + std::to_string(i) + " (" + f.Describe() + ")");
  }
  for (std::size_t i = 0; i < nodal_masses_.size(); ++i) {
    const NodalMass& nodal = nodal_masses_[i];
    const std::string what = "point mass " + std::to_string(i);
    check_node(nodal.node, what);
    if (!(std::isfinite(nodal.J(0, 0)) && nodal.J(0, 0) > 0.0)) {
      throw InvalidParameter("mass", what + " mass = " + FormatNumber(nodal.J(0, 0)) + " kg: must be > 0");
    }
  }
  // Loads: existing nodes, finite values, valid time functions.
  for (const GravityLoad& g : gravity_) {
    if (!g.g.allFinite()) throw std::invalid_argument("gravity = " + FormatVector(g.g) + " m/s2: must be finite");
    ValidateFunction(g.f, "gravity");
  }
  for (std::size_t i = 0; i < forces_.size(); ++i) {
    const std::string what = "nodal force " + std::to_string(i);
    check_node(forces_[i].node, what);
    if (!forces_[i].force.allFinite())
      throw std::invalid_argument(what + " = " + FormatVector(forces_[i].force) + " N: must be finite");
    ValidateFunction(forces_[i].f, what);
  }
  for (std::size_t i = 0; i < distributed_.size(); ++i) ValidateFunction(distributed_[i].f, "distributed force");
  for (std::size_t i = 0; i < moments_.size(); ++i) {
    const std::string what = "nodal moment " + std::to_string(i);
    check_node(moments_[i].node, what);
    if (!moments_[i].moment.allFinite()) {
      throw std::invalid_argument(what + " = " + FormatVector(moments_[i].moment) + " N m: must be finite");
    }
    ValidateFunction(moments_[i].f, what);
  }
}

}  // namespace ancf
