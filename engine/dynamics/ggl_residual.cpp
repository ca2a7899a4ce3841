// GGL residual and Jacobian assembly (see ggl_residual.hpp).
#include "engine/dynamics/ggl_residual.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ancf {
namespace {

// Block indices of the placements below.
enum Block { kQqDiag, kQvIdentity, kQmu, kVq, kVv, kVlambda, kLambdaQ, kMuQ, kMuV, kQqHessian };

// Coordinate pairs of the nonlinear constraints (where (G^T mu)_q can be nonzero).
CscPattern HessianPattern(const Assembly& assembly) {
  std::vector<std::pair<Index, Index>> entries;
  for (const auto& c : assembly.model().constraints()) {
    if (c->is_linear()) continue;
    for (int a : c->dofs()) {
      for (int b : c->dofs()) entries.emplace_back(a, b);
    }
  }
  return MakePattern(assembly.num_q(), assembly.num_q(), std::move(entries));
}

}  // namespace

GglSystem::GglSystem(const Assembly& assembly)
    : eom_(assembly),
      n_(assembly.num_q()),
      m_(assembly.num_lambda()),
      identity_(IdentityPattern(n_)),
      hessian_(HessianPattern(assembly)),
      system_(2 * n_ + 2 * m_,
              {
                  {&identity_, 0, 0, false},                        // cj I
                  {&identity_, 0, n_, false},                       // -I
                  {&assembly.g_pattern(), 0, 2 * n_ + m_, true},    // G^T (mu)
                  {&assembly.qq_pattern(), n_, 0, false},           // K_t + (G^T lambda)_q
                  {&assembly.qq_pattern(), n_, n_, false},          // cj M + C_t
                  {&assembly.g_pattern(), n_, 2 * n_, true},        // G^T (lambda)
                  {&assembly.g_pattern(), 2 * n_, 0, false},        // G
                  {&assembly.g_pattern(), 2 * n_ + m_, 0, false},   // (G v)_q
                  {&assembly.g_pattern(), 2 * n_ + m_, n_, false},  // G
                  {&hessian_, 0, 0, false},                         // (G^T mu)_q
              }),
      q_(n_),
      v_(n_),
      lambda_(m_),
      mu_(m_),
      phi_t_(m_),
      kvals_(hessian_.nnz() > 0 ? static_cast<std::size_t>(assembly.qq_pattern().nnz()) : 0),
      gq_vals_(static_cast<std::size_t>(assembly.g_pattern().nnz()), 0.0),
      hvals_(static_cast<std::size_t>(hessian_.nnz())),
      ones_(static_cast<std::size_t>(n_), 1.0) {
  for (Index c = 0; c < hessian_.cols; ++c) {
    for (Index k = hessian_.colptr[c]; k < hessian_.colptr[c + 1]; ++k) {
      hessian_slots_.push_back(assembly.qq_pattern().Find(hessian_.rowind[k], c));
    }
  }
}

bool GglSystem::Residual(double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                         const Eigen::Ref<const Eigen::VectorXd>& yp, Eigen::Ref<Eigen::VectorXd> r) {
  const Instant at{t, 1.0};
  q_ = y.segment(0, n_);
  v_ = y.segment(n_, n_);
  lambda_ = y.segment(2 * n_, m_);
  mu_ = y.segment(2 * n_ + m_, m_);
  const bool ok = eom_.Evaluate(at, q_, v_);
  // F_q = q' - v + G^T mu, F_v = M v' - Q + G^T lambda (sparse products written in place).
  r.segment(0, n_) = yp.segment(0, n_) - v_;
  r.segment(0, n_).noalias() += eom_.G().transpose() * mu_;
  eom_.CalcResidual(1.0, yp.segment(n_, n_), lambda_, r.segment(n_, n_));
  if (m_ > 0) {
    // F_lam = Phi, F_mu = G v + Phi_t.
    assembly().CalcPhi(at, q_, r.segment(2 * n_, m_));
    assembly().CalcPhiT(at, q_, phi_t_);
    r.segment(2 * n_ + m_, m_).noalias() = eom_.G() * v_;
    r.segment(2 * n_ + m_, m_) += phi_t_;
  }
  return ok && r.allFinite();
}

bool GglSystem::Jacobian(double t, double cj, const Eigen::Ref<const Eigen::VectorXd>& y, std::span<double> values) {
  const Instant at{t, 1.0};
  q_ = y.segment(0, n_);
  v_ = y.segment(n_, n_);
  lambda_ = y.segment(2 * n_, m_);
  mu_ = y.segment(2 * n_ + m_, m_);
  // Zeroed: the position, lambda and mu columns. The velocity columns are assigned block by
  // block (-I, cj M, G: disjoint row ranges that cover them), which saves zeroing a third of
  // the values.
  const auto& colptr = system_.pattern().colptr;
  std::fill(values.begin(), values.begin() + colptr[static_cast<std::size_t>(n_)], 0.0);
  std::fill(values.begin() + colptr[static_cast<std::size_t>(2 * n_)], values.end(), 0.0);
  eom_.EvaluateConstraintJacobian(at, q_);
  const std::span<const double> gvals = eom_.constraint_jacobian();
  // Row block F_q: cj I + (G^T mu)_q, -I, G^T.
  system_.Scatter(kQqDiag, cj, ones_, values);
  system_.Assign(kQvIdentity, -1.0, ones_, values);
  system_.Scatter(kQmu, 1.0, gvals, values);
  if (hessian_.nnz() > 0) {
    // AddConstraintHessian writes only the hessian_ slots of the coordinate pattern.
    for (Index slot : hessian_slots_) kvals_[static_cast<std::size_t>(slot)] = 0.0;
    assembly().AddConstraintHessian(at, q_, mu_, 1.0, kvals_);
    for (std::size_t k = 0; k < hessian_slots_.size(); ++k)
      hvals_[k] = kvals_[static_cast<std::size_t>(hessian_slots_[k])];
    system_.Scatter(kQqHessian, 1.0, hvals_, values);
  }
  // Row block F_v: dF_v/dq = K_t + (G^T lambda)_q and dF_v/dv + cj dF_v/dv' = C_t + cj M (the
  // equation of motion's tangent with weights wK = 1 and wC = 1, wM = cj), G^T; added straight
  // into the values.
  bool ok = eom_.AddTangent(at, q_, v_, lambda_, 1.0, 0.0, 0.0, system_.Placed(kVq, values));
  ok = eom_.SetTangent(at, q_, v_, lambda_, 0.0, 1.0, cj, system_.Placed(kVv, values)) && ok;
  system_.Scatter(kVlambda, 1.0, gvals, values);
  // Row blocks F_lam: G; F_mu: (G v + Phi_t)_q, G.
  system_.Scatter(kLambdaQ, 1.0, gvals, values);
  assembly().CalcVelocityConstraintJacobian(at, q_, v_, gq_vals_);
  system_.Scatter(kMuQ, 1.0, gq_vals_, values);
  system_.Assign(kMuV, 1.0, gvals, values);
  // Finite values without scanning them: the element blocks were checked one by one
  // (AddTangent), the identity and mass blocks are finite, and the constraint blocks are
  // checked here; the constraint Hessians are finite for a finite state.
  const auto finite = [](std::span<const double> x) {
    return std::all_of(x.begin(), x.end(), [](double e) { return std::isfinite(e); });
  };
  return ok && std::isfinite(cj) && y.allFinite() && finite(gvals) && finite(gq_vals_) && finite(hvals_);
}

}  // namespace ancf
