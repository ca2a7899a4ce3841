// Force elements between two bodies or a body and the ground (docs/theory.md §4.7), their
// points and axes given as joints are (joints.hpp): in global coordinates at the reference,
// fixed in each side's local basis, so that markers and directions are linear in the nodes'
// coordinates. With d = p_i - p_j, l = |d|, e = d / l:
//   spring-damper            f_i = -(k (l - l0) + c l') e on p_i, -f_i on p_j      [N]
//   rotational spring-damper tau = -(k theta + c theta') about the revolute axis     [N m]
//                            theta = atan2(c_i . b2_j, c_i . b1_j) in (-pi, pi]
//   torque                   M = T f(t) a_i on i (a_i: the axis fixed on i), -M on j [N m]
// each with its analytic tangent in x and in xdot. A moment M reaches a node's slopes through the
// virtual rotation of its frame, 1/2 M x g^k on r_k (loads.hpp).
#pragma once

#include <memory>

#include "constraints/joints.hpp"
#include "engine/model/force_element.hpp"

namespace ancf {

// theta(x) of a revolute between sides i and j about axis (the rotation of i relative to j from
// the reference, right-handed), with its gradient and Hessian in x = [node i, node j]; the
// angle of the revolute's drive row and of the `angle` probe.
class RelativeAngle {
 public:
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxForceDofs, 1>;
  using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxForceDofs, kMaxForceDofs>;
  // Throws InvalidParameter as MakeJoint (axis, node, to).
  RelativeAngle(const JointSide& i, const JointSide& j, const Vec3& axis);
  int num_dofs() const { return dofs_; }
  double Value(const ConstVecRef& x) const;
  // theta, d theta/dx and d^2 theta/dx^2; false when the marker directions vanish.
  bool Derivatives(const ConstVecRef& x, double& theta, Vector& g, Square& h) const;

 private:
  int dofs_;
  DotTerm cos_, sin_;  // c_i . b1_j and c_i . b2_j
};

struct SpringDamperSpec {
  JointSide node, to;
  Vec3 point = Vec3::Zero();   // on node [m], global at the reference
  Vec3 point2 = Vec3::Zero();  // on to [m]
  double stiffness = 0.0;      // k [N/m] >= 0
  double damping = 0.0;        // c [N s/m] >= 0
  double length = -1.0;        // l0 [m] >= 0; < 0: the reference distance
};
// Throws InvalidParameter (stiffness, damping, length, point, point2, to) on a negative or
// non-finite value, both zero, points that coincide at the reference, or a zero free length.
std::unique_ptr<ForceElement> MakeSpringDamper(const SpringDamperSpec& spec);

struct RotationalSpringDamperSpec {
  JointSide node, to;
  Vec3 axis = Vec3::UnitZ();  // [-], the revolute's axis
  double stiffness = 0.0;     // [N m/rad] >= 0
  double damping = 0.0;       // [N m s/rad] >= 0
};
std::unique_ptr<ForceElement> MakeRotationalSpringDamper(const RotationalSpringDamperSpec& spec);

struct TorqueSpec {
  JointSide node, to;         // to: the reaction's side, or the ground
  Vec3 axis = Vec3::UnitZ();  // [-], fixed on node
  double torque = 0.0;        // T [N m]
  TimeFunction function;      // f(t)
};
std::unique_ptr<ForceElement> MakeTorque(const TorqueSpec& spec);

}  // namespace ancf
