// Rigid bodies in natural coordinates (see rigid_body.hpp).
#include "engine/model/rigid_body.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "engine/base/errors.hpp"
#include "engine/base/format.hpp"
#include "engine/model/bilinear_constraint.hpp"

namespace ancf {
namespace {

// Directions shorter than this are taken as zero, and y_axis parallel to x_axis when its part
// perpendicular to it is shorter than kParallelLimit times its length [-].
constexpr double kMinDirectionNorm = 1e-12;
constexpr double kParallelLimit = 1e-6;

Vec3 Direction(const Vec3& v, const char* key) {
  if (!v.allFinite() || !(v.norm() > kMinDirectionNorm)) {
    throw InvalidParameter(key, std::string(key) + " = " + FormatVector(v) + ": must be a nonzero finite direction");
  }
  return v.normalized();
}

void CheckInertia(const Mat3& I) {
  if (!I.allFinite()) throw InvalidParameter("inertia", "inertia: must be finite");
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 0.0) {
    throw InvalidParameter("inertia", "inertia: must be symmetric");
  }
  const std::string unit = " kg m^2";
  const bool diagonal = I(0, 1) == 0.0 && I(0, 2) == 0.0 && I(1, 2) == 0.0;
  if (diagonal) {
    // The named moments: each positive and below the sum of the other two.
    const char* names[] = {"Ixx", "Iyy", "Izz"};
    for (int k = 0; k < 3; ++k) {
      if (!(I(k, k) > 0.0)) {
        throw InvalidParameter(
            "inertia", std::string("inertia ") + names[k] + " = " + FormatNumber(I(k, k)) + unit + ": must be > 0");
      }
    }
    for (int k = 0; k < 3; ++k) {
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      if (!(I(k, k) < I(a, a) + I(b, b))) {
        throw InvalidParameter("inertia", std::string("inertia ") + names[k] + " = " + FormatNumber(I(k, k)) + unit +
                                              ": must be < " + names[std::min(a, b)] + " + " + names[std::max(a, b)] +
                                              " = " + FormatNumber(I(a, a) + I(b, b)) + unit +
                                              " (triangle inequality of the principal moments)");
      }
    }
    return;
  }
  const Vec3 moments = Eigen::SelfAdjointEigenSolver<Mat3>(I, Eigen::EigenvaluesOnly).eigenvalues();  // ascending
  if (!(moments(0) > 0.0)) {
    throw InvalidParameter(
        "inertia", "inertia: must be positive definite (principal moments " + FormatVector(moments) + unit + ")");
  }
  if (!(moments(2) < moments(0) + moments(1))) {
    throw InvalidParameter("inertia", "inertia: the largest principal moment " + FormatNumber(moments(2)) + unit +
                                          " must be < the sum of the other two " +
                                          FormatNumber(moments(0) + moments(1)) + unit + " (triangle inequality)");
  }
}

void CheckFields(const RigidBodySpec& spec) {
  RequireParameter(std::isfinite(spec.mass) && spec.mass > 0.0, "mass", spec.mass, "kg", "> 0");
  CheckInertia(spec.inertia);
  if (!spec.position.allFinite()) {
    throw InvalidParameter("position", "position = " + FormatVector(spec.position) + " m: must be finite");
  }
  const Vec3 x = Direction(spec.x_axis, "x_axis");
  const Vec3 y = Direction(spec.y_axis, "y_axis");
  if ((y - y.dot(x) * x).norm() < kParallelLimit) {
    throw InvalidParameter("y_axis", "y_axis = " + FormatVector(spec.y_axis) +
                                         " is parallel to x_axis = " + FormatVector(spec.x_axis) + ": must not be");
  }
  const Vec3& size = spec.visual_size;
  if (!size.allFinite() || !(size.isZero(0.0) || size.minCoeff() > 0.0)) {
    throw InvalidParameter("visual.size",
                           "visual.size = " + FormatVector(size) +
                               " m: must be three sides > 0 (or left out: the box of the body's inertia)");
  }
  if (!spec.visual_center.allFinite()) {
    throw InvalidParameter("visual.center",
                           "visual.center = " + FormatVector(spec.visual_center) + " m: must be finite");
  }
}

}  // namespace

void Validate(const RigidBodySpec& spec) {
  try {
    CheckFields(spec);
  } catch (const InvalidParameter& e) {
    throw InvalidParameter(e.key(), "rigid body '" + spec.name + "' " + e.what());
  }
}

Mat3 RigidBodyFrame(const RigidBodySpec& spec) {
  const Vec3 x = spec.x_axis.normalized();
  const Vec3 y = (spec.y_axis - spec.y_axis.dot(x) * x).normalized();
  Mat3 frame;
  frame << x, y, x.cross(y);
  return frame;
}

Eigen::Matrix4d RigidBodyMassBlock(const RigidBodySpec& spec) {
  Eigen::Matrix4d block = Eigen::Matrix4d::Zero();
  block(0, 0) = spec.mass;
  block.bottomRightCorner<3, 3>() = 0.5 * spec.inertia.trace() * Mat3::Identity() - spec.inertia;
  return block;
}

Vec3 RigidBodyBox(const RigidBodySpec& spec) {
  if (!spec.visual_size.isZero(0.0)) return spec.visual_size;
  return (12.0 / spec.mass * RigidBodyMassBlock(spec).bottomRightCorner<3, 3>().diagonal()).cwiseSqrt();
}

double RigidBodyLength(const RigidBodySpec& spec) {
  return std::sqrt(RigidBodyMassBlock(spec).bottomRightCorner<3, 3>().trace() / spec.mass);
}

std::unique_ptr<Constraint> MakeRigidity(const RigidBodySpec& spec, int node) {
  const double length = RigidBodyLength(spec);
  // The axes u, v, w are the node's vectors 1, 2, 3.
  const auto axis = [](int k) {
    NodalCombination y;
    y.alpha[static_cast<std::size_t>(k)] = 1.0;
    return y;
  };
  std::vector<BilinearRow> rows;
  for (int k = 1; k <= 3; ++k) {
    BilinearRow row;
    row.terms.push_back({0.5 * length, axis(k), axis(k)});
    row.constant = -0.5 * length;
    rows.push_back(std::move(row));
  }
  for (const auto& [a, b] : {std::pair{1, 2}, std::pair{2, 3}, std::pair{3, 1}}) {
    BilinearRow row;
    row.terms.push_back({length, axis(a), axis(b)});
    rows.push_back(std::move(row));
  }
  return std::make_unique<BilinearConstraint>("rigid-body", "rigidity of rigid body '" + spec.name + "'",
                                              std::vector<int>{node}, std::move(rows));
}

}  // namespace ancf
