// Fixed-size Eigen types shared by the element kernels (docs/theory.md §1.2: 12 coordinates per node,
// element coordinates e = [node A (12), node B (12)], component 3k+i of shape function k, axis i).
#pragma once

#include <Eigen/Core>

namespace ancf {

inline constexpr int kNodeDofs = 12;
inline constexpr int kElementDofs = 24;
inline constexpr int kShapeFunctions = 8;

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec8 = Eigen::Matrix<double, 8, 1>;
using Mat8 = Eigen::Matrix<double, 8, 8>;
using Mat83 = Eigen::Matrix<double, 8, 3>;
using Mat38 = Eigen::Matrix<double, 3, 8>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec24 = Eigen::Matrix<double, 24, 1>;
using Mat24 = Eigen::Matrix<double, 24, 24>;

// The element coordinates viewed as 3x8: column k is the nodal vector of shape function k.
inline Eigen::Map<const Mat38> AsNodalVectors(const Vec24& e) { return Eigen::Map<const Mat38>(e.data()); }

}  // namespace ancf
