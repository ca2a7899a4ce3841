// Follower nodal moment: generalized force 1/2 M x g^k and its Jacobian (see loads.hpp).
#include "engine/model/loads.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace ancf {
namespace {

Mat3 Cross(const Vec3& a) {
  Mat3 m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

}  // namespace

bool CalcDualBasis(const Vec9& slopes, Mat3& dual) {
  const Mat3 J = Eigen::Map<const Mat3>(slopes.data());
  const double det = J.determinant();
  if (!(det > 0.0)) return false;
  dual = J.inverse().transpose();
  return true;
}

bool CalcFollowerMomentForce(const Vec9& slopes, const Vec3& M, Vec9& Q) {
  Mat3 dual;
  if (!CalcDualBasis(slopes, dual)) return false;
  for (int k = 0; k < 3; ++k) Q.segment<3>(3 * k) = 0.5 * M.cross(dual.col(k));
  return true;
}

bool CalcFollowerMomentJacobian(const Vec9& slopes, const Vec3& M, Mat9& dQ) {
  Mat3 dual;
  if (!CalcDualBasis(slopes, dual)) return false;
  // dg^k/dr_l = -g^l g^k^T, so dQ_k/dr_l = -1/2 [M]x g^l g^k^T.
  const Mat3 mx = Cross(M);
  for (int k = 0; k < 3; ++k) {
    for (int l = 0; l < 3; ++l) dQ.block<3, 3>(3 * k, 3 * l) = -0.5 * mx * dual.col(l) * dual.col(k).transpose();
  }
  return true;
}

}  // namespace ancf
