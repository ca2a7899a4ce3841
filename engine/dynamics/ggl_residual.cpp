// GGL residual and Jacobian assembly (see ggl_residual.hpp).
#include "engine/dynamics/ggl_residual.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ancf {
namespace {

// Block indices of the placements below.
enum Block { kQq, kQvIdentity, kQmu, kVq, kVv, kVlambda, kLambdaQ, kMuQ, kMuV };

// Coordinate pairs of the nonlinear constraints (where (G^T mu)_q can be nonzero).
std::vector<std::pair<Index, Index>> HessianEntries(const Assembly& assembly) {
  std::vector<std::pair<Index, Index>> entries;
  for (const auto& c : assembly.model().constraints()) {
    if (c->is_linear()) continue;
    for (int a : c->dofs()) {
      for (int b : c->dofs()) entries.emplace_back(a, b);
    }
  }
  return entries;
}

// The pattern of cj I + (G^T mu)_q: the diagonal and the Hessian entries.
CscPattern DiagonalAndHessianPattern(const Assembly& assembly) {
  std::vector<std::pair<Index, Index>> entries = HessianEntries(assembly);
  for (Index i = 0; i < assembly.num_q(); ++i) entries.emplace_back(i, i);
  return MakePattern(assembly.num_q(), assembly.num_q(), std::move(entries));
}

}  // namespace

GglSystem::GglSystem(const Assembly& assembly)
    : eom_(assembly),
      n_(assembly.num_q()),
      m_(assembly.num_lambda()),
      identity_(IdentityPattern(n_)),
      qq_top_(DiagonalAndHessianPattern(assembly)),
      system_(2 * n_ + 2 * m_,
              {
                  {&qq_top_, 0, 0, false},                          // cj I + (G^T mu)_q
                  {&identity_, 0, n_, false},                       // -I
                  {&assembly.g_pattern(), 0, 2 * n_ + m_, true},    // G^T (mu)
                  {&assembly.qq_pattern(), n_, 0, false},           // K_t + (G^T lambda)_q
                  {&assembly.qq_pattern(), n_, n_, false},          // cj M + C_t
                  {&assembly.g_pattern(), n_, 2 * n_, true},        // G^T (lambda)
                  {&assembly.g_pattern(), 2 * n_, 0, false},        // G
                  {&assembly.g_pattern(), 2 * n_ + m_, 0, false},   // (G v)_q
                  {&assembly.g_pattern(), 2 * n_ + m_, n_, false},  // G
              }),
      q_(n_),
      v_(n_),
      lambda_(m_),
      mu_(m_),
      phi_t_(m_),
      gq_vals_(static_cast<std::size_t>(assembly.g_pattern().nnz()), 0.0),
      top_vals_(static_cast<std::size_t>(qq_top_.nnz())),
      ones_(static_cast<std::size_t>(n_), 1.0) {
  for (Index c = 0; c < n_; ++c) top_diagonal_.push_back(qq_top_.Find(c, c));
  // The Hessian's slots in the coordinate pattern and in qq_top_, once per entry.
  const CscPattern hessian = MakePattern(n_, n_, HessianEntries(assembly));
  for (Index c = 0; c < hessian.cols; ++c) {
    for (Index k = hessian.colptr[c]; k < hessian.colptr[c + 1]; ++k) {
      hessian_slots_.push_back(assembly.qq_pattern().Find(hessian.rowind[k], c));
      hessian_top_slots_.push_back(qq_top_.Find(hessian.rowind[k], c));
    }
  }
  if (!hessian_slots_.empty()) kvals_.assign(static_cast<std::size_t>(assembly.qq_pattern().nnz()), 0.0);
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
  // Every value is assigned block by block (the blocks cover the pattern and do not overlap),
  // nothing zeroed first.
  eom_.EvaluateConstraintJacobian(at, q_);
  const std::span<const double> gvals = eom_.constraint_jacobian();
  // Row block F_q: cj I + (G^T mu)_q, -I, G^T.
  std::fill(top_vals_.begin(), top_vals_.end(), 0.0);
  for (Index slot : top_diagonal_) top_vals_[static_cast<std::size_t>(slot)] = cj;
  if (!hessian_slots_.empty()) {
    // AddConstraintHessian writes only the Hessian's slots of the coordinate pattern.
    for (Index slot : hessian_slots_) kvals_[static_cast<std::size_t>(slot)] = 0.0;
    assembly().AddConstraintHessian(at, q_, mu_, 1.0, kvals_);
    for (std::size_t k = 0; k < hessian_slots_.size(); ++k)
      top_vals_[static_cast<std::size_t>(hessian_top_slots_[k])] += kvals_[static_cast<std::size_t>(hessian_slots_[k])];
  }
  system_.Assign(kQq, 1.0, top_vals_, values);
  system_.Assign(kQvIdentity, -1.0, ones_, values);
  system_.Assign(kQmu, 1.0, gvals, values);
  // Row block F_v: dF_v/dq = K_t + (G^T lambda)_q and dF_v/dv + cj dF_v/dv' = C_t + cj M (the
  // equation of motion's tangent with weights wK = 1 and wC = 1, wM = cj), G^T; assigned straight
  // into the values.
  bool ok = eom_.SetTangent(at, q_, v_, lambda_, 1.0, 0.0, 0.0, system_.Placed(kVq, values));
  ok = eom_.SetTangent(at, q_, v_, lambda_, 0.0, 1.0, cj, system_.Placed(kVv, values)) && ok;
  system_.Assign(kVlambda, 1.0, gvals, values);
  // Row blocks F_lam: G; F_mu: (G v + Phi_t)_q, G.
  system_.Assign(kLambdaQ, 1.0, gvals, values);
  assembly().CalcVelocityConstraintJacobian(at, q_, v_, gq_vals_);
  system_.Assign(kMuQ, 1.0, gq_vals_, values);
  system_.Assign(kMuV, 1.0, gvals, values);
  // Finite values without scanning them: the element blocks were checked one by one
  // (SetTangent), the identity and mass blocks are finite, the constraint Hessians (G^T lambda)_q
  // are finite for a finite state, and the constraint blocks and cj I + (G^T mu)_q are checked
  // here.
  const auto finite = [](std::span<const double> x) {
    return std::all_of(x.begin(), x.end(), [](double e) { return std::isfinite(e); });
  };
  return ok && std::isfinite(cj) && y.allFinite() && finite(gvals) && finite(gq_vals_) && finite(top_vals_);
}

}  // namespace ancf
