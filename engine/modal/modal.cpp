// Dense constrained modal analysis and mode classification (see modal.hpp).
#include "engine/modal/modal.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

// A share above this makes the mode that kind; otherwise it is mixed [-].
constexpr double kDominantShare = 0.5;

// Masks of the coordinates that carry each kind of motion, in the body frame (e1 axis, e2 = y,
// e3 = z) of each node: axial r.e1, r_x.e1; bending about z r.e2, r_x.e2, r_y.e1; bending
// about y r.e3, r_x.e3, r_z.e1; torsion r_y.e3, r_z.e2. Each part is phi restricted to those
// components, mapped back to global coordinates.
EnergySplit Split(const Model& model, const Eigen::MatrixXd& M, const Eigen::VectorXd& phi) {
  const int n = model.num_dofs();
  Eigen::VectorXd parts[4];
  for (auto& p : parts) p = Eigen::VectorXd::Zero(n);
  for (const Body& body : model.bodies()) {
    const Mat3& R = body.frame;
    for (int node : body.nodes) {
      // Local components of the four nodal vectors.
      Vec3 c[4];
      for (int k = 0; k < 4; ++k) c[k] = R.transpose() * phi.segment<3>(NodeDof(node, 3 * k));
      // (part, vector k, local axis i)
      const int table[][3] = {{0, 0, 0}, {0, 1, 0}, {2, 0, 1}, {2, 1, 1}, {2, 2, 0},
                              {1, 0, 2}, {1, 1, 2}, {1, 3, 0}, {3, 2, 2}, {3, 3, 1}};
      for (const auto& t : table) {
        parts[t[0]].segment<3>(NodeDof(node, 3 * t[1])) += c[t[1]](t[2]) * R.col(t[2]);
      }
    }
  }
  const double total = phi.dot(M * phi);
  EnergySplit s;
  s.axial = parts[0].dot(M * parts[0]) / total;
  s.bending_y = parts[1].dot(M * parts[1]) / total;
  s.bending_z = parts[2].dot(M * parts[2]) / total;
  s.torsion = parts[3].dot(M * parts[3]) / total;
  return s;
}

std::string Kind(const EnergySplit& s) {
  const std::pair<double, const char*> shares[] = {
      {s.axial, "axial"}, {s.bending_y, "bending-y"}, {s.bending_z, "bending-z"}, {s.torsion, "torsion"}};
  for (const auto& [share, name] : shares) {
    if (share > kDominantShare) return name;
  }
  return "mixed";
}

}  // namespace

ModalResult ComputeModes(const Assembly& assembly, const Eigen::VectorXd& q, const Eigen::VectorXd& lambda,
                         const ModalSettings& settings) {
  if (settings.modes < 1) throw std::invalid_argument("modes = " + std::to_string(settings.modes) + ": must be >= 1");
  const int n = assembly.num_q(), m = assembly.num_lambda();
  if (q.size() != n || lambda.size() != m) {
    throw std::invalid_argument("modal analysis: q has " + std::to_string(q.size()) + " entries (expected " +
                                std::to_string(n) + "), lambda " + std::to_string(lambda.size()) + " (expected " +
                                std::to_string(m) + ")");
  }
  const Instant at{0.0, 1.0};
  // Tangent stiffness with load stiffness and constraint Hessian, and the mass.
  std::vector<double> k(static_cast<std::size_t>(assembly.qq_pattern().nnz()), 0.0);
  assembly.AddTangent(at, q, Eigen::VectorXd::Zero(n), 1.0, 0.0, 0.0, k);
  assembly.AddConstraintHessian(at, q, lambda, 1.0, k);
  Eigen::MatrixXd K(View(assembly.qq_pattern(), k));
  const Eigen::MatrixXd M(View(assembly.qq_pattern(), assembly.mass_values()));
  K = 0.5 * (K + K.transpose());
  // Null-space basis of Phi_q (linearized constraints).
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n);
  if (m > 0) {
    std::vector<double> g(static_cast<std::size_t>(assembly.g_pattern().nnz()));
    assembly.CalcConstraintJacobian(at, q, g);
    const Eigen::MatrixXd G(View(assembly.g_pattern(), g));
    T = Eigen::FullPivLU<Eigen::MatrixXd>(G).kernel();
  }
  const Eigen::MatrixXd Kr = T.transpose() * K * T;
  Eigen::MatrixXd Mr = T.transpose() * M * T;
  Mr = 0.5 * (Mr + Mr.transpose());
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(Kr, Mr);
  ModalResult result;
  if (eig.info() != Eigen::Success) {
    result.report.message = "generalized eigenproblem failed (mass matrix not positive definite on the constraint null space)";
    result.report.flag = "EIGEN_FAIL";
    return result;
  }
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  const int count = std::min<int>(settings.modes, static_cast<int>(eig.eigenvalues().size()));
  for (int i = 0; i < count; ++i) {
    Mode mode;
    mode.index = i + 1;
    const double w2 = eig.eigenvalues()(i);
    const bool rigid = std::abs(w2) <= settings.rigid_threshold * largest;
    mode.omega_rad_s = rigid ? 0.0 : std::sqrt(std::max(w2, 0.0));
    mode.frequency_hz = mode.omega_rad_s / (2.0 * std::numbers::pi);
    mode.shape = T * eig.eigenvectors().col(i);
    mode.shape /= std::sqrt(mode.shape.dot(M * mode.shape));
    mode.energy_split = Split(assembly.model(), M, mode.shape);
    mode.kind = rigid ? "rigid" : Kind(mode.energy_split);
    result.modes.push_back(std::move(mode));
  }
  result.report.status = SolveReport::Status::kSuccess;
  result.report.flag = "EIGEN_OK";
  result.report.message = std::to_string(count) + " modes of " + std::to_string(eig.eigenvalues().size()) +
                          " (dense, null space of dimension " + std::to_string(T.cols()) + ")";
  return result;
}

}  // namespace ancf
