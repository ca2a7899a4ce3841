// Nodal frames by Gram-Schmidt and rotation vectors via Eigen's angle-axis conversion.
#include "engine/model/kinematics.hpp"

#include <Eigen/Geometry>

#include "engine/model/dofs.hpp"

namespace ancf {

Vec3 NodePosition(const Eigen::VectorXd& q, int node) { return q.segment<3>(NodeDof(node, kPosition)); }

Mat3 NodeFrame(const Eigen::VectorXd& q, int node) {
  const Vec3 rx = q.segment<3>(NodeDof(node, kSlopeX));
  const Vec3 ry = q.segment<3>(NodeDof(node, kSlopeY));
  Mat3 R;
  R.col(0) = rx.normalized();
  R.col(1) = (ry - ry.dot(R.col(0)) * R.col(0)).normalized();
  R.col(2) = R.col(0).cross(R.col(1));
  return R;
}

Vec3 RotationVector(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Vec3 NodeRotation(const Eigen::VectorXd& q, const Eigen::VectorXd& q0, int node) {
  return RotationVector(NodeFrame(q, node) * NodeFrame(q0, node).transpose());
}

Vec3 CenterOfMass(const Model& model, const Eigen::VectorXd& q) {
  Vec3 first_moment = Vec3::Zero();
  for (const ModelElement& e : model.elements()) {
    const Vec8& shape = e.element.gravity_shape();
    for (int k = 0; k < kShapeFunctions; ++k)
      first_moment += shape(k) * q.segment<3>(NodeDof(e.nodes[k / 4], 3 * (k % 4)));
  }
  return first_moment / model.mass();
}

}  // namespace ancf
