// A constraint linear in its coordinates (docs/theory.md §5.2), the form of every support and
// node-to-node kind:
//   Phi = A x - (c + s a f(t)),   Phi_q = A,   Phi_t = -s a f'(t),   gamma = s a f''(t),
// with constant rows A (size x dofs), the fixed part c, an optional prescribed part a f(t)
// scaled by the load factor s = Instant::scale (rheonomic when a is given), and no Hessian. Units
// of each row: those of its equation (m for positions, dimensionless for gradients).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/model/constraint.hpp"
#include "engine/model/time_function.hpp"

namespace ancf {

class LinearConstraint final : public Constraint {
 public:
  // A has dofs.size() columns and one row per equation; c has A.rows() entries; a is empty
  // (scleronomic) or has A.rows() entries, multiplied by f. The kind's factory has checked the
  // values; sizes that do not match are a std::logic_error.
  LinearConstraint(std::string kind, std::string description, std::vector<int> dofs, std::vector<int> nodes,
                   Eigen::MatrixXd A, Eigen::VectorXd c, Eigen::VectorXd a = {}, TimeFunction f = {});

  bool is_linear() const override { return true; }
  void CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const override;
  void CalcJacobian(const ConstVecRef& x, const Instant& at, MatRef G) const override;
  void CalcPhiT(const ConstVecRef& x, const Instant& at, VecRef phi_t) const override;
  void CalcGamma(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, VecRef gamma) const override;

 private:
  Eigen::MatrixXd A_;
  Eigen::VectorXd c_;
  Eigen::VectorXd a_;
  TimeFunction f_;
};

}  // namespace ancf
