// Linear constraints: Phi = A x - (c + s a f(t)) row by row (see linear_constraint.hpp).
#include "constraints/linear_constraint.hpp"

#include <stdexcept>
#include <utility>

namespace ancf {

LinearConstraint::LinearConstraint(std::string kind, std::string description, std::vector<int> dofs,
                                   std::vector<int> nodes, Eigen::MatrixXd A, Eigen::VectorXd c, Eigen::VectorXd a,
                                   TimeFunction f)
    : Constraint(std::move(kind), std::move(description), static_cast<int>(A.rows()), std::move(dofs),
                 std::move(nodes)),
      A_(std::move(A)),
      c_(std::move(c)),
      a_(std::move(a)),
      f_(f) {
  if (A_.cols() != static_cast<Eigen::Index>(this->dofs().size()) || c_.size() != A_.rows() ||
      (a_.size() != 0 && a_.size() != A_.rows())) {
    throw std::logic_error(Describe() + ": the rows, the fixed part and the prescribed part differ in size");
  }
}

void LinearConstraint::CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const {
  // Each row in column order (A x)_i over its nonzero coefficients (a non-finite coordinate
  // spoils only its own rows), less its target c_i + s a_i f(t).
  for (Eigen::Index i = 0; i < A_.rows(); ++i) {
    double sum = 0.0;
    for (Eigen::Index j = 0; j < A_.cols(); ++j) {
      if (A_(i, j) != 0.0) sum += A_(i, j) * x(j);
    }
    const double target = a_.size() == 0 ? c_(i) : c_(i) + at.scale * a_(i) * f_.Value(at.t);
    phi(i) = sum - target;
  }
}

void LinearConstraint::CalcJacobian(const ConstVecRef&, const Instant&, MatRef G) const { G = A_; }

void LinearConstraint::CalcPhiT(const ConstVecRef&, const Instant& at, VecRef phi_t) const {
  if (a_.size() == 0) {
    phi_t.setZero();
    return;
  }
  for (Eigen::Index i = 0; i < a_.size(); ++i) phi_t(i) = -at.scale * a_(i) * f_.Rate(at.t);
}

void LinearConstraint::CalcGamma(const ConstVecRef&, const ConstVecRef&, const Instant& at, VecRef gamma) const {
  if (a_.size() == 0) {
    gamma.setZero();
    return;
  }
  for (Eigen::Index i = 0; i < a_.size(); ++i) gamma(i) = at.scale * a_(i) * f_.Acceleration(at.t);
}

}  // namespace ancf
