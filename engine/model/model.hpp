// The multibody model (docs/library.md, section 3): nodes with 12 coordinates, beams meshed with
// tapered ANCF elements sharing nodes, rigid bodies (one node each), point masses, constraints,
// force elements and loads. Built by Add* calls, then checked once by Validate(); analyses read it as const.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/element/beam_element.hpp"
#include "engine/model/beam_shape.hpp"
#include "engine/model/constraint.hpp"
#include "engine/model/force_element.hpp"
#include "engine/model/loads.hpp"
#include "engine/model/rigid_body.hpp"

namespace ancf {

using Vec12 = Eigen::Matrix<double, 12, 1>;

// A beam of N elements from start along its shape (lines and arcs: equal elements by arc
// length; a curve through points: one element between consecutive points, whose start, axis
// and length follow from the points); y_axis gives the section's y direction at the start (made
// perpendicular to axis by Gram-Schmidt), z = axis x y; both directions are normalized (the
// body keeps the normalized ones). Along a curve the section frame follows the tangent without
// twist (unless the shape gives y axes). The section tapers linearly over the arc length: a0,
// b0 at the start, a1, b1 at the end, so each element gets its own end sides. The reference is
// stress-free: positions on the axis, gradients equal to the local frame (tangent, y, z).
struct TaperedBeamSpec {
  std::string name = "beam";
  Vec3 start = Vec3::Zero();    // [m]
  Vec3 axis = Vec3::UnitX();    // direction [-], nonzero
  Vec3 y_axis = Vec3::UnitY();  // direction [-], not parallel to axis
  double length = 1.0;          // [m]; an arc's is radius x angle (set by the model)
  BeamShape shape;
  int elements = 1;
  Section section{0.01, 0.03, 0.01, 0.03};  // sides at start (a0, b0) and end (a1, b1) [m]
  Material material;
  Taper taper = Taper::kII;
  Quadrature quadrature;
  Formulation formulation = Formulation::kContinuum;
};

// Throws InvalidParameter naming the first bad field of spec (as Model::AddTaperedBeam).
void Validate(const TaperedBeamSpec& spec);

struct Body {
  std::string name;
  TaperedBeamSpec spec;
  std::vector<int> nodes;     // global node indices from start to end
  std::vector<int> elements;  // global element indices from start to end
  std::vector<double> arc;    // arc length from the start to each element's first node and the end [m]
  bool closed = false;        // a ring: the last element ends at the first node (nodes has one per element)
  Mat3 frame;                 // reference frame (axis, y, z) at the start as columns
};

struct RigidBody {
  std::string name;
  RigidBodySpec spec;
  int node;    // its node [r, u, v, w]
  Mat3 frame;  // body axes at the reference as columns
};

// A constant mass on one node's coordinates: M += J (x) I3 on the node's four vectors, gravity
// Q_k += J(k, 0) g on vector k (J symmetric positive semi-definite; [kg] on r, [kg m^2] on the
// axes). A rigid body's is Jbar; a point mass m on a node is m on r alone.
struct NodalMass {
  int node = 0;
  Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
};

struct ModelElement {
  BeamElement element;
  int body;
  std::array<int, 2> nodes;  // global node indices of nodes A and B
};

class Model {
 public:
  Model() = default;
  Model(Model&&) = default;
  Model& operator=(Model&&) = default;

  // Add a tapered beam; returns its body index. Throws InvalidParameter on a bad spec, its key
  // that of the spec's field ("length", "section.a0", "quadrature[0]"; the material's "E", ...).
  int AddTaperedBeam(const TaperedBeamSpec& spec);
  // Add a rigid body: a node [r, u, v, w] at its reference position and axes, its mass, and its
  // rigidity constraint (kind "rigid-body"); returns its index in rigid_bodies(). Throws
  // InvalidParameter on a bad spec (Validate(RigidBodySpec)).
  int AddRigidBody(const RigidBodySpec& spec);
  // Add a point mass [kg] > 0 on the position of node (validated by Validate()).
  void AddPointMass(int node, double mass);
  // Add a constraint (owned by the model); returns its index.
  int AddConstraint(std::unique_ptr<Constraint> constraint);
  // Name constraint c in messages by label (a model file's "joints[2] 'pin'"); ConstraintName
  // gives "<label> (<description>)", or "constraint <c> (<description>)" without a label.
  void LabelConstraint(int c, std::string label);
  std::string ConstraintName(int c) const;
  // Keep only the equations rows of constraint c (SelectRows): the removal of redundant ones.
  void KeepConstraintRows(int c, std::vector<int> rows);
  // Add a force element (owned by the model); returns its index.
  int AddForceElement(std::unique_ptr<ForceElement> element);
  void AddGravity(const GravityLoad& load) { gravity_.push_back(load); }
  void AddNodalForce(const NodalForce& load) { forces_.push_back(load); }
  void AddNodalMoment(const NodalMoment& load) { moments_.push_back(load); }
  // Add a distributed force on a beam; throws InvalidParameter (keys body, force, range) on a
  // missing body, a non-finite force or a range outside the body.
  void AddDistributedForce(const DistributedForce& load);

  // Throws std::invalid_argument naming the first problem: no bodies, a constraint or load on
  // a missing node, duplicated constraints, non-finite load values, invalid time functions.
  void Validate() const;

  int num_nodes() const { return static_cast<int>(reference_.size() / kNodeDofs); }
  int num_dofs() const { return static_cast<int>(reference_.size()); }
  const Eigen::VectorXd& reference() const { return reference_; }
  Vec12 node_reference(int node) const { return reference_.segment<kNodeDofs>(kNodeDofs * node); }
  const std::vector<Body>& bodies() const { return bodies_; }
  const std::vector<ModelElement>& elements() const { return elements_; }
  const std::vector<RigidBody>& rigid_bodies() const { return rigid_bodies_; }
  const std::vector<NodalMass>& nodal_masses() const { return nodal_masses_; }
  const std::vector<std::unique_ptr<Constraint>>& constraints() const { return constraints_; }
  const std::vector<std::unique_ptr<ForceElement>>& force_elements() const { return force_elements_; }
  const std::vector<GravityLoad>& gravity() const { return gravity_; }
  const std::vector<NodalForce>& forces() const { return forces_; }
  const std::vector<NodalMoment>& moments() const { return moments_; }
  const std::vector<DistributedForce>& distributed_forces() const { return distributed_; }
  // Whether node is a rigid body's (else it is a beam's).
  bool IsRigidBodyNode(int node) const;
  // Sum of the element, rigid-body and point masses [kg].
  double mass() const;

 private:
  Eigen::VectorXd reference_;
  std::vector<Body> bodies_;
  std::vector<ModelElement> elements_;
  std::vector<RigidBody> rigid_bodies_;
  std::vector<NodalMass> nodal_masses_;
  std::vector<std::unique_ptr<Constraint>> constraints_;
  std::vector<std::string> constraint_labels_;  // one per constraint, "" when none
  std::vector<std::unique_ptr<ForceElement>> force_elements_;
  std::vector<GravityLoad> gravity_;
  std::vector<NodalForce> forces_;
  std::vector<NodalMoment> moments_;
  std::vector<DistributedForce> distributed_;
};

}  // namespace ancf
