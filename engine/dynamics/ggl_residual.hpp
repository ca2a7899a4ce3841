// The stabilized index-2 (Gear-Gupta-Leimkuhler) residual DAE handed to IDA (docs/theory.md
// §7.1-7.2), y = [q, v, lambda, mu]:
//   F_q   = q' - v + G^T mu
//   F_v   = M v' - Q(t, q, v) + G^T lambda
//   F_lam = Phi(q, t)
//   F_mu  = G v + Phi_t
// with G = Phi_q, and its Jacobian dF/dy + cj dF/dy' into one fixed CSC pattern:
//   [ cj I + (G^T mu)_q       -I            0     G^T ]
//   [ K_t + (G^T lambda)_q    cj M + C_t    G^T   0   ]
//   [ G                       0             0     0   ]
//   [ (G v + Phi_t)_q         G             0     0   ]
// ((Phi_t)_q is nonzero for a drive whose axis moves with the bodies.)
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/assembly/equation_of_motion.hpp"

namespace ancf {

class GglSystem {
 public:
  explicit GglSystem(const Assembly& assembly);
  explicit GglSystem(Assembly&&) = delete;

  int size() const { return 2 * n_ + 2 * m_; }
  int num_q() const { return n_; }
  int num_lambda() const { return m_; }
  const CscPattern& pattern() const { return system_.pattern(); }
  const Assembly& assembly() const { return eom_.assembly(); }

  // r = F(t, y, y'); false on a non-finite value or an inverted frame (recoverable for IDA).
  bool Residual(double t, const Eigen::Ref<const Eigen::VectorXd>& y, const Eigen::Ref<const Eigen::VectorXd>& yp,
                Eigen::Ref<Eigen::VectorXd> r);
  // values (in pattern() order, overwritten) = dF/dy + cj dF/dy'; false as Residual.
  bool Jacobian(double t, double cj, const Eigen::Ref<const Eigen::VectorXd>& y, std::span<double> values);

 private:
  EquationOfMotion eom_;  // F_v = M v' - Q + G^T lambda, its forces and G
  int n_, m_;
  CscPattern identity_;
  CscPattern qq_top_;  // cj I + (G^T mu)_q: the diagonal and the nonlinear constraints' pairs
  BlockSystem system_;
  // Scratch sized once.
  Eigen::VectorXd q_, v_, lambda_, mu_, phi_t_;
  std::vector<double> kvals_;  // coordinate-pattern values for (G^T mu)_q (nonlinear constraints only)
  std::vector<double> gq_vals_;
  std::vector<double> top_vals_;          // qq_top_ values
  std::vector<Index> top_diagonal_;       // qq_top_ slot of each diagonal entry
  std::vector<Index> hessian_slots_;      // coordinate-pattern slot of each Hessian entry
  std::vector<Index> hessian_top_slots_;  // its qq_top_ slot
  std::vector<double> ones_;
};

}  // namespace ancf
