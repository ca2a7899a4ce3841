// The equations of motion and their tangent (see equation_of_motion.hpp).
#include "engine/assembly/equation_of_motion.hpp"

namespace ancf {

EquationOfMotion::EquationOfMotion(const Assembly& assembly)
    : assembly_(assembly),
      n_(assembly.num_q()),
      m_(assembly.num_lambda()),
      Q_(Eigen::VectorXd::Zero(n_)),
      Ma_(n_),
      gvals_(static_cast<std::size_t>(assembly.g_pattern().nnz()), 0.0),
      g_q_(n_) {}

bool EquationOfMotion::Evaluate(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const bool ok = assembly_.CalcForces(at, q, v, Q_);
  EvaluateConstraintJacobian(at, q);
  return ok;
}

void EquationOfMotion::EvaluateConstraintJacobian(const Instant& at, const Eigen::VectorXd& q) {
  if (g_valid_ && g_at_.t == at.t && g_at_.scale == at.scale && g_q_ == q) return;
  assembly_.CalcConstraintJacobian(at, q, gvals_);
  g_valid_ = true;
  g_at_ = at;
  g_q_ = q;
}

void EquationOfMotion::CalcForceResidual(const Eigen::VectorXd& lambda, Eigen::Ref<Eigen::VectorXd> f) const {
  f = -Q_;
  if (m_ > 0) f.noalias() += G().transpose() * lambda;
}

void EquationOfMotion::CalcResidual(double wM, const Eigen::Ref<const Eigen::VectorXd>& a,
                                    const Eigen::VectorXd& lambda, Eigen::Ref<Eigen::VectorXd> r, double wH,
                                    const Eigen::VectorXd* f_h) {
  // Inertia and forces, the weighted earlier force residual, then the constraint forces.
  if (wM != 0.0) {
    assembly_.MultiplyMass(a, Ma_);
    r = wM * Ma_ - Q_;
  } else {
    r = -Q_;
  }
  if (wH != 0.0) r += wH * *f_h;
  if (m_ > 0) r.noalias() += G().transpose() * lambda;
}

bool EquationOfMotion::AddTangent(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                  const Eigen::VectorXd& lambda, double wK, double wC, double wM,
                                  const BlockValues& h) const {
  return Tangent(at, q, v, lambda, wK, wC, wM, h, false);
}

bool EquationOfMotion::SetTangent(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                  const Eigen::VectorXd& lambda, double wK, double wC, double wM,
                                  const BlockValues& h) const {
  return Tangent(at, q, v, lambda, wK, wC, wM, h, true);
}

bool EquationOfMotion::Tangent(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                               const Eigen::VectorXd& lambda, double wK, double wC, double wM, const BlockValues& h,
                               bool assign) const {
  const bool ok =
      assign ? assembly_.SetTangent(at, q, v, wK, wC, wM, h) : assembly_.AddTangent(at, q, v, wK, wC, wM, h);
  if (wK != 0.0 && m_ > 0) assembly_.AddConstraintHessian(at, q, lambda, wK, h);
  return ok;
}

}  // namespace ancf
