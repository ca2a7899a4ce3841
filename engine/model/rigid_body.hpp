// Rigid bodies in natural coordinates (docs/theory.md §4.2): one node q_b = [r, u, v, w], the
// centre of mass and the three body axes, in the layout of a beam node [r, r_x, r_y, r_z]. A
// material point with body coordinates X (from the centre of mass) is at r + X_1 u + X_2 v + X_3 w,
// so the mass matrix is constant, M_b = Jbar (x) I3 with
//   Jbar = [[m, 0], [0, J]],   J = int rho X X^T dV = 1/2 tr(I_c) 1 - I_c,
// I_c the inertia tensor about the centre of mass in body axes. Gravity acts on r alone. Six
// rigidity equations keep the axes orthonormal, each times the body's length l (the root mean
// square distance of its mass from the centre, sqrt(tr J / m)) so that its multiplier is a force:
//   l (u.u - 1)/2, l (v.v - 1)/2, l (w.w - 1)/2, l u.v, l v.w, l w.u.
// No gyroscopic term appears: the rigidity multipliers carry it.
#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

#include "engine/base/types.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

struct RigidBodySpec {
  std::string name = "rigid";
  double mass = 1.0;                // [kg] > 0
  Mat3 inertia = Mat3::Identity();  // about the centre of mass in body axes [kg m^2], tensor
                                    // components (off-diagonal Ixy = -int rho X_1 X_2 dV)
  Vec3 position = Vec3::Zero();     // centre of mass at the reference [m]
  Vec3 x_axis = Vec3::UnitX();      // body x axis at the reference [-], nonzero
  Vec3 y_axis = Vec3::UnitY();      // body y axis [-], made perpendicular to x; z = x cross y
  // The box drawn for the body in ParaView, along the body axes: its sides [m] (zero: the box of
  // the body's mass and second moments, sides sqrt(12 J_kk / m)) and its centre in body
  // coordinates [m]. No effect on the dynamics.
  Vec3 visual_size = Vec3::Zero();
  Vec3 visual_center = Vec3::Zero();
};

// The drawn box's sides [m]: visual_size, or the box of equal mass and second moments.
Vec3 RigidBodyBox(const RigidBodySpec& spec);

// Throws InvalidParameter (keys mass, inertia, position, x_axis, y_axis, visual.size,
// visual.center) unless the mass is
// positive, the inertia finite, symmetric and positive definite with principal moments that
// satisfy the strict triangle inequalities (I3 < I1 + I2: otherwise J is not positive definite
// and a rotation would carry no mass), the axes nonzero and not parallel, and the visual box's
// sides zero (all three) or positive.
void Validate(const RigidBodySpec& spec);

// The body axes (x, y, z) as columns of an orthonormal frame; spec validated first.
Mat3 RigidBodyFrame(const RigidBodySpec& spec);

// Jbar (4 x 4): m, and J = 1/2 tr(I_c) 1 - I_c.
Eigen::Matrix4d RigidBodyMassBlock(const RigidBodySpec& spec);

// The body's length l = sqrt(tr J / m) [m], the root mean square distance of its mass from the
// centre.
double RigidBodyLength(const RigidBodySpec& spec);

// The six rigidity equations of the body on node.
std::unique_ptr<Constraint> MakeRigidity(const RigidBodySpec& spec, int node);

}  // namespace ancf
