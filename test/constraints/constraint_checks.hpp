// Shared harness for every constraint kind: shape of dofs(), Phi = 0 at a consistent and != 0 at
// an inconsistent configuration, Phi_q against central differences of Phi, the Hessian term
// against central differences of Phi_q^T lambda, Phi_t against a central difference in t, and
// gamma through d^2 Phi/dt^2 = Phi_q a - gamma along the trajectory q(t) = q + t v + t^2 a / 2.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "constraints/joints.hpp"
#include "engine/model/constraint.hpp"
#include "engine/model/dofs.hpp"

namespace ancf::test {

// Nodes of the test systems (36 coordinates); constraints refer to nodes 0..2.
inline constexpr int kTestNodes = 3;
// Spacing of the reference nodes along x [m].
inline constexpr double kNodeSpacing = 0.5;

// Absolute bound on |Phi| at a consistent configuration, relative to max(1, |q|): a handful of
// roundings of O(1) coordinates [m or -].
inline constexpr double kPhiZeroTolerance = 1e-13;
// Smallest |Phi| accepted as a violation: the inconsistent configurations violate by >= 1e-2.
inline constexpr double kViolationMin = 1e-3;
// Central-difference step in q [m or -] and t [s]: for O(1) coordinates the round-off
// eps |Phi| / h is ~1e-10 and the truncation h^2 |Phi'''| ~1e-12.
inline constexpr double kFdStep = 1e-6;
// Relative tolerance of a first central difference against the analytic derivative, on the
// scale max(1, largest entry); well above the ~1e-10 round-off.
inline constexpr double kFdRelTolerance = 1e-7;
// Time step of the second difference in t [s]: round-off 4 eps |Phi| / h^2 ~ 1e-9, and Phi is
// exactly quadratic in t along the trajectory for constraints linear in q whose explicit time
// dependence is at most quadratic (otherwise ConstraintCase::phi_tttt bounds the truncation).
inline constexpr double kFdTimeStep = 1e-3;
// Relative tolerance of the second difference, on the scale max(1, |q| + |v| + |a|).
inline constexpr double kFd2RelTolerance = 1e-6;

// Largest absolute entry, 0 for an empty matrix.
inline double MaxAbs(const Eigen::Ref<const Eigen::MatrixXd>& m) { return m.size() ? m.cwiseAbs().maxCoeff() : 0.0; }

// x = q[dofs()].
inline Eigen::VectorXd Gather(const Constraint& c, const Eigen::VectorXd& q) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(c.dofs().size()));
  for (std::size_t i = 0; i < c.dofs().size(); ++i) x(static_cast<Eigen::Index>(i)) = q(c.dofs()[i]);
  return x;
}

inline Eigen::VectorXd EvalPhi(const Constraint& c, const Eigen::VectorXd& q, const Instant& at) {
  Eigen::VectorXd phi = Eigen::VectorXd::Constant(c.size(), std::nan(""));
  c.CalcPhi(Gather(c, q), at, phi);
  return phi;
}

inline Eigen::MatrixXd EvalJacobian(const Constraint& c, const Eigen::VectorXd& q, const Instant& at) {
  Eigen::MatrixXd G = Eigen::MatrixXd::Constant(c.size(), static_cast<Eigen::Index>(c.dofs().size()), std::nan(""));
  c.CalcJacobian(Gather(c, q), at, G);
  return G;
}

inline Eigen::VectorXd EvalPhiT(const Constraint& c, const Eigen::VectorXd& q, const Instant& at) {
  Eigen::VectorXd phi_t = Eigen::VectorXd::Constant(c.size(), std::nan(""));
  c.CalcPhiT(Gather(c, q), at, phi_t);
  return phi_t;
}

inline Eigen::VectorXd EvalGamma(const Constraint& c, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                 const Instant& at) {
  Eigen::VectorXd gamma = Eigen::VectorXd::Constant(c.size(), std::nan(""));
  c.CalcGamma(Gather(c, q), Gather(c, v), at, gamma);
  return gamma;
}

// Uniform random coordinates in [-1, 1] for all kTestNodes nodes.
inline Eigen::VectorXd RandomCoordinates(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(kNodeDofs * kTestNodes);
  for (Eigen::Index i = 0; i < q.size(); ++i) q(i) = u(rng);
  return q;
}

// Straight beam along x: node n at (n kNodeSpacing, 0, 0) m with gradients e_x, e_y, e_z.
inline Eigen::VectorXd ReferenceCoordinates() {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kNodeDofs * kTestNodes);
  for (int n = 0; n < kTestNodes; ++n) {
    q(NodeDof(n, kPosition)) = n * kNodeSpacing;
    q.segment<3>(NodeDof(n, kSlopeX)) = Vec3::UnitX();
    q.segment<3>(NodeDof(n, kSlopeY)) = Vec3::UnitY();
    q.segment<3>(NodeDof(n, kSlopeZ)) = Vec3::UnitZ();
  }
  return q;
}

// Apply the rotation R to the three gradients of node (the node frame turns, r stays).
inline void RotateNodeFrame(Eigen::VectorXd& q, int node, const Mat3& R) {
  for (int offset : {kSlopeX, kSlopeY, kSlopeZ}) {
    const Vec3 slope = q.segment<3>(NodeDof(node, offset));
    q.segment<3>(NodeDof(node, offset)) = R * slope;
  }
}

// Node `node` of q as a joint side, with its coordinates in q as the reference.
inline JointSide Side(const Eigen::VectorXd& q, int node) {
  JointSide side;
  side.node = node;
  side.q0 = q.segment<kNodeDofs>(NodeDof(node, 0));
  side.name = "node " + std::to_string(node);
  return side;
}

// Rotation by angle [rad] about axis (normalized here).
inline Mat3 Rotation(double angle, const Vec3& axis) { return Eigen::AngleAxisd(angle, axis.normalized()).matrix(); }

// max |Phi| at q.
inline double Violation(const Constraint& c, const Eigen::VectorXd& q, const Instant& at = {}) {
  return MaxAbs(EvalPhi(c, q, at));
}

// The message of the std::invalid_argument thrown by make(), or "" (and a failure) if none is.
template <class Make>
std::string InvalidArgumentMessage(Make make) {
  try {
    make();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument thrown";
  return "";
}

// Expect make() to throw std::invalid_argument whose message contains name.
template <class Make>
void ExpectInvalid(Make make, const std::string& name) {
  const std::string message = InvalidArgumentMessage(make);
  EXPECT_NE(message.find(name), std::string::npos) << "message '" << message << "' does not name " << name;
}

// Configurations and instant the generic checks run at.
struct ConstraintCase {
  Eigen::VectorXd q_consistent;    // Phi = 0 here
  Eigen::VectorXd q_inconsistent;  // Phi != 0 here
  Eigen::VectorXd v_consistent;    // Phi_q v + Phi_t = 0 at q_consistent
  Instant at;
  bool rheonomic = false;  // false: Phi_t = 0 and, if linear, gamma = 0 are required
  // Bound on |d^4 Phi / dt^4| at fixed q within kFdTimeStep of at.t: the second difference in
  // CheckGamma is exact to h^2 / 12 times it.
  double phi_tttt = 0.0;
};

// dofs() sorted, unique, each inside the 12 coordinates of one of nodes(); size() > 0.
inline void CheckDofs(const Constraint& c) {
  const std::vector<int>& dofs = c.dofs();
  EXPECT_GT(c.size(), 0);
  ASSERT_FALSE(dofs.empty());
  ASSERT_FALSE(c.nodes().empty());
  EXPECT_TRUE(std::is_sorted(dofs.begin(), dofs.end()));
  EXPECT_EQ(std::adjacent_find(dofs.begin(), dofs.end()), dofs.end()) << "repeated dof";
  for (int dof : dofs) {
    const bool owned = std::any_of(c.nodes().begin(), c.nodes().end(),
                                   [dof](int node) { return dof >= NodeDof(node, 0) && dof < NodeDof(node + 1, 0); });
    EXPECT_TRUE(owned) << "dof " << dof << " outside the constraint's nodes";
    EXPECT_LT(dof, kNodeDofs * kTestNodes);
  }
}

// Phi_q against central differences of Phi at q.
inline void CheckJacobian(const Constraint& c, const Eigen::VectorXd& q, const Instant& at) {
  const Eigen::MatrixXd G = EvalJacobian(c, q, at);
  ASSERT_TRUE(G.allFinite()) << "CalcJacobian left entries unset";
  Eigen::MatrixXd G_fd(G.rows(), G.cols());
  for (std::size_t j = 0; j < c.dofs().size(); ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp(c.dofs()[j]) += kFdStep;
    qm(c.dofs()[j]) -= kFdStep;
    G_fd.col(static_cast<Eigen::Index>(j)) = (EvalPhi(c, qp, at) - EvalPhi(c, qm, at)) / (2.0 * kFdStep);
  }
  EXPECT_LE(MaxAbs(G - G_fd), kFdRelTolerance * std::max(1.0, MaxAbs(G))) << "Phi_q\n" << G << "\nFD\n" << G_fd;
}

// AddHessian accumulates w d(Phi_q^T lambda)/dx: against central differences of Phi_q^T lambda
// with random lambda, w; a zero result is tested against the same absolute, scaled bound.
inline void CheckHessian(const Constraint& c, const Eigen::VectorXd& q, const Instant& at, std::mt19937& rng) {
  const Eigen::Index n = static_cast<Eigen::Index>(c.dofs().size());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd lambda(c.size());
  for (Eigen::Index i = 0; i < lambda.size(); ++i) lambda(i) = u(rng);
  const double w = 0.5 + 0.5 * u(rng);
  Eigen::MatrixXd H0(n, n);
  for (Eigen::Index i = 0; i < H0.size(); ++i) H0(i) = u(rng);
  Eigen::MatrixXd H = H0;
  c.AddHessian(Gather(c, q), at, lambda, w, H);
  Eigen::MatrixXd H_fd(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp(c.dofs()[static_cast<std::size_t>(j)]) += kFdStep;
    qm(c.dofs()[static_cast<std::size_t>(j)]) -= kFdStep;
    const Eigen::MatrixXd dG = EvalJacobian(c, qp, at) - EvalJacobian(c, qm, at);
    H_fd.col(j) = w * dG.transpose() * lambda / (2.0 * kFdStep);
  }
  const double scale = std::max(1.0, MaxAbs(lambda) * MaxAbs(EvalJacobian(c, q, at)));
  EXPECT_LE(MaxAbs(H - H0 - H_fd), kFdRelTolerance * scale);
}

// Phi_t against a central difference of Phi in t at fixed q.
inline void CheckPhiT(const Constraint& c, const Eigen::VectorXd& q, const Instant& at) {
  const Eigen::VectorXd phi_t = EvalPhiT(c, q, at);
  ASSERT_TRUE(phi_t.allFinite()) << "CalcPhiT left entries unset";
  const Instant later{at.t + kFdStep, at.scale}, earlier{at.t - kFdStep, at.scale};
  const Eigen::VectorXd fd = (EvalPhi(c, q, later) - EvalPhi(c, q, earlier)) / (2.0 * kFdStep);
  EXPECT_LE(MaxAbs(phi_t - fd), kFdRelTolerance * std::max(1.0, MaxAbs(phi_t))) << phi_t.transpose();
}

// gamma through d^2/dt^2 Phi(q(t), t) = Phi_q a - gamma along q(t) = q + (t - t0) v + (t - t0)^2 a / 2.
inline void CheckGamma(const Constraint& c, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                       const Eigen::VectorXd& a, const Instant& at, double phi_tttt) {
  const Eigen::VectorXd gamma = EvalGamma(c, q, v, at);
  ASSERT_TRUE(gamma.allFinite()) << "CalcGamma left entries unset";
  const double h = kFdTimeStep;
  const Eigen::VectorXd q_next = q + h * v + 0.5 * h * h * a, q_prev = q - h * v + 0.5 * h * h * a;
  const Eigen::VectorXd d2 =
      (EvalPhi(c, q_next, {at.t + h, at.scale}) - 2.0 * EvalPhi(c, q, at) + EvalPhi(c, q_prev, {at.t - h, at.scale})) /
      (h * h);
  const Eigen::VectorXd expected = EvalJacobian(c, q, at) * Gather(c, a) - gamma;
  const double scale = std::max(1.0, MaxAbs(q) + MaxAbs(v) + MaxAbs(a));
  const double truncation = h * h / 12.0 * phi_tttt;
  EXPECT_LE(MaxAbs(d2 - expected), kFd2RelTolerance * scale + truncation) << "d2Phi/dt2 " << d2.transpose();
}

// All generic checks of one constraint.
inline void CheckConstraint(const Constraint& c, const ConstraintCase& k) {
  SCOPED_TRACE(c.kind() + ": " + c.Describe());
  std::mt19937 rng(20240611);
  CheckDofs(c);
  // Phi vanishes at the consistent configuration and not at the inconsistent one.
  EXPECT_LE(Violation(c, k.q_consistent, k.at), kPhiZeroTolerance * std::max(1.0, MaxAbs(k.q_consistent)));
  EXPECT_GT(Violation(c, k.q_inconsistent, k.at), kViolationMin);
  // The consistent velocity satisfies Phi_q v + Phi_t = 0.
  const Eigen::VectorXd v_residual =
      EvalJacobian(c, k.q_consistent, k.at) * Gather(c, k.v_consistent) + EvalPhiT(c, k.q_consistent, k.at);
  EXPECT_LE(MaxAbs(v_residual), kPhiZeroTolerance * std::max(1.0, MaxAbs(k.v_consistent)));
  // Derivatives at the consistent, the inconsistent and a random configuration.
  const Eigen::VectorXd q_random = RandomCoordinates(rng);
  for (const Eigen::VectorXd* q : {&k.q_consistent, &k.q_inconsistent, &q_random}) {
    CheckJacobian(c, *q, k.at);
    CheckHessian(c, *q, k.at, rng);
    CheckPhiT(c, *q, k.at);
  }
  // gamma along trajectories through the consistent state and a random one.
  const Eigen::VectorXd v_random = RandomCoordinates(rng), a_random = RandomCoordinates(rng);
  CheckGamma(c, k.q_consistent, k.v_consistent, a_random, k.at, k.phi_tttt);
  CheckGamma(c, q_random, v_random, a_random, k.at, k.phi_tttt);
  // Linear: constant Phi_q.
  if (c.is_linear()) {
    EXPECT_LE(MaxAbs(EvalJacobian(c, q_random, k.at) - EvalJacobian(c, k.q_consistent, k.at)), 0.0);
  }
  // Scleronomic: Phi_t = 0, and gamma = 0 as well when linear.
  if (!k.rheonomic) {
    EXPECT_EQ(MaxAbs(EvalPhiT(c, q_random, k.at)), 0.0);
    if (c.is_linear()) {
      EXPECT_EQ(MaxAbs(EvalGamma(c, q_random, v_random, k.at)), 0.0);
    }
  }
}

}  // namespace ancf::test
