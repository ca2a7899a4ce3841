// Kinematic read-outs of a configuration: nodal position and the nodal frame built by
// Gram-Schmidt from r_x then r_y (the rotation of a node for output), and rotation vectors.
#pragma once

#include <Eigen/Core>

#include "engine/base/types.hpp"
#include "engine/model/model.hpp"

namespace ancf {

// Position r of a node [m].
Vec3 NodePosition(const Eigen::VectorXd& q, int node);
// Orthonormal frame [e1 e2 e3]: e1 = r_x / |r_x|, e2 = r_y minus its e1 part, normalized,
// e3 = e1 x e2.
Mat3 NodeFrame(const Eigen::VectorXd& q, int node);
// Rotation vector (axis times angle in [0, pi]) of a rotation matrix [rad].
Vec3 RotationVector(const Mat3& R);
// Rotation vector of a node's frame relative to its frame in q0 [rad].
Vec3 NodeRotation(const Eigen::VectorXd& q, const Eigen::VectorXd& q0, int node);
// Centre of mass (1/m) int rho r dV = (1/m) sum_k (int rho s_k dV) e_k over the elements [m].
Vec3 CenterOfMass(const Model& model, const Eigen::VectorXd& q);

}  // namespace ancf
