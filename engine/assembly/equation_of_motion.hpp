// The equations of motion of a model, written once (docs/theory.md §6.1):
//   R = wM M a - Q(t, q, v) + Phi_q^T lambda + wH f_h,      Phi(q, t) = 0,
// with Q = Q_ext - f_int - f_damp and the force residual f = -Q + Phi_q^T lambda (f_h: an
// earlier state's, the force average of HHT), and their tangent
//   H += wK (-dQ/dq + d(Phi_q^T lambda)/dq) + wC (-dQ/dv) + wM M.
// Every analysis only picks the weights (docs/theory.md §6.2): statics (a = 0: wM = 0; wK = 1),
// the GGL residual of IDA (wM = 1 with a = v'; tangent blocks wK = 1 and wC = 1, wM = cj),
// generalized-alpha (wM, wH of the scheme; tangent wK = beta h^2, wC = gamma h, wM = scaled
// mass weight), consistent initial conditions (the tangent M alone), modal (K and M apart).
// An EquationOfMotion is one analysis' evaluator: it keeps the forces Q and G = Phi_q of the
// state it last evaluated, so Phi_q is evaluated once per state (the Jacobian of a residual
// evaluated before at the same state reuses it). It is not shared between threads; the
// Assembly it reads is.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/assembly/assembly.hpp"

namespace ancf {

class EquationOfMotion {
 public:
  // The assembly must outlive the evaluator.
  explicit EquationOfMotion(const Assembly& assembly);
  explicit EquationOfMotion(Assembly&&) = delete;

  const Assembly& assembly() const { return assembly_; }
  int num_q() const { return n_; }
  int num_lambda() const { return m_; }

  // Q(t, q, v) and G = Phi_q(q) at a state. False when the forces cannot be evaluated
  // (non-finite value, inverted element or loaded node frame); G is evaluated even then.
  bool Evaluate(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  // G = Phi_q(q) only, unless the last evaluation was at this (at, q) already.
  void EvaluateConstraintJacobian(const Instant& at, const Eigen::VectorXd& q);

  // Of the last evaluation: the forces Q [N, N m] and G (values in the constraint pattern's
  // order, and as a sparse view).
  const Eigen::VectorXd& forces() const { return Q_; }
  std::span<const double> constraint_jacobian() const { return gvals_; }
  Eigen::Map<const SparseMatrix> G() const { return View(assembly_.g_pattern(), gvals_); }

  // f = -Q + G^T lambda at the last evaluation [N, N m].
  void CalcForceResidual(const Eigen::VectorXd& lambda, Eigen::Ref<Eigen::VectorXd> f) const;
  // r = wM M a - Q + wH f_h + G^T lambda at the last evaluation (a is not read when wM = 0,
  // f_h not when wH = 0) [N, N m].
  void CalcResidual(double wM, const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::VectorXd& lambda,
                    Eigen::Ref<Eigen::VectorXd> r, double wH = 0.0, const Eigen::VectorXd* f_h = nullptr);

  // h += wK (-dQ/dq + (G^T lambda)_q) + wC (-dQ/dv) + wM M at (at, q, v, lambda): the assembly's
  // tangent, then the constraint Hessian with weight wK. h as for Assembly::AddTangent; false as
  // Assembly::AddTangent.
  bool AddTangent(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
                  double wK, double wC, double wM, const BlockValues& h) const;
  // The same sum with every entry of the coordinate pattern assigned, so h needs no zeroing first
  // (Assembly::SetTangent: with wK != 0 bitwise the values of zeroing and AddTangent).
  bool SetTangent(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
                  double wK, double wC, double wM, const BlockValues& h) const;

 private:
  // AddTangent, or SetTangent (assign).
  bool Tangent(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
               double wK, double wC, double wM, const BlockValues& h, bool assign) const;
  const Assembly& assembly_;
  int n_, m_;
  Eigen::VectorXd Q_, Ma_;
  std::vector<double> gvals_;
  // The state G was evaluated at.
  bool g_valid_ = false;
  Instant g_at_;
  Eigen::VectorXd g_q_;
};

}  // namespace ancf
