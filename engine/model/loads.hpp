// External loads of a model (docs/theory.md §4), each scaled by a time function:
//   gravity       Q_g = sum_e (int rho s dV) (x) g,
//   nodal force   dead force on the position coordinates of a node,
//   nodal moment  follower moment M on the slope coordinates through the virtual rotation of the
//                 nodal frame: with J = [r_x r_y r_z] and the dual basis g^k = J^-T e_k,
//                 delta theta = 1/2 sum_k g^k x delta r_k, so Q on r_k is 1/2 M x g^k
//                 (Recuero et al. 2016); its load stiffness is dQ_k/dr_l = -1/2 [M]x g^l g^k^T.
#pragma once

#include "engine/base/types.hpp"
#include "engine/model/time_function.hpp"

namespace ancf {

struct GravityLoad {
  Vec3 g = Vec3::Zero();  // [m/s^2]
  TimeFunction f;
};

struct NodalForce {
  int node = 0;
  Vec3 force = Vec3::Zero();  // [N]
  TimeFunction f;
};

// A force per unit length [N/m] along a beam body's axis, over the whole body or the arc-length
// range [s0, s1] [m] (s1 < 0: to the end), scaled by f: dead (global, constant) or following the
// section, f_1 r_x + f_2 r_y + f_3 r_z with the gradients on the axis (linear in q).
struct DistributedForce {
  int body = 0;               // index in Model::bodies()
  Vec3 force = Vec3::Zero();  // [N/m], global (dead) or in the section's gradients (follower)
  bool follower = false;
  double s0 = 0.0, s1 = -1.0;  // [m]
  TimeFunction f;
};

struct NodalMoment {
  int node = 0;
  Vec3 moment = Vec3::Zero();  // [N m]
  TimeFunction f;
};

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

// Dual basis g^k = J^-T e_k of a node's slopes, as the columns of dual; false when det J <= 0.
bool CalcDualBasis(const Vec9& slopes, Mat3& dual);

// Generalized force of moment M [N m] on the slopes s = [r_x, r_y, r_z] of a node (9 values).
// Returns false (and leaves Q untouched) when J is singular (det J <= 0: inverted node frame).
bool CalcFollowerMomentForce(const Vec9& slopes, const Vec3& M, Vec9& Q);
// dQ/ds (9 x 9) of CalcFollowerMomentForce; false when J is singular.
bool CalcFollowerMomentJacobian(const Vec9& slopes, const Vec3& M, Mat9& dQ);

}  // namespace ancf
