// The saddle-point (KKT) system of every constrained solve (docs/theory.md §6.4),
//   [H  G^T] [x]   [b]
//   [G  0  ] [y] = [c],
// with H (n x n) on the coordinate pattern and G = Phi_q (m x n) on the constraint pattern, laid
// out once in one CSC pattern. Statics (H = K, in KINSOL's matrix), generalized-alpha (H = the
// scaled iteration matrix), consistent initial conditions (H = M) and modal analysis
// (H = K - sigma M) fill it; KLU analyses the pattern once, on the first factorization, and
// refactors after. Generalized-alpha's matrix is factorized by the dense-block LU instead
// (Factorization::kBlocks, block_lu.hpp), 3 to 4 times faster on a beam, with KLU as its
// fallback. Values are in pattern() order: the system's own, or a solver's array of
// the same layout.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/linalg/block_lu.hpp"
#include "engine/linalg/klu_solver.hpp"
#include "engine/linalg/pattern.hpp"

namespace ancf {

// Which factorization a system uses: KLU always, or the dense-block LU (BlockLu) while it
// succeeds, with KLU from its first failure on (for a matrix whose coordinate block is near
// positive definite: the generalized-alpha iteration matrix).
enum class Factorization { kKlu, kBlocks };

class KktSystem {
 public:
  // h: n x n, g: m x n (both must outlive the system); scaling: KLU's row scaling.
  KktSystem(const CscPattern& h, const CscPattern& g, RowScaling scaling = RowScaling::kMax,
            Factorization factorization = Factorization::kKlu);
  KktSystem(const KktSystem&) = delete;
  KktSystem& operator=(const KktSystem&) = delete;

  Index num_q() const { return n_; }
  Index num_lambda() const { return m_; }
  const CscPattern& pattern() const { return system_.pattern(); }

  // The system's own values (zero when first used, allocated then; statics hands them to KINSOL
  // as its Jacobian matrix).
  std::span<double> values();
  // The H block of values, to add an assembled matrix straight in (BlockValues of the h pattern).
  BlockValues H(std::span<double> values) const { return system_.Placed(0, values); }
  BlockValues H() { return H(values()); }
  // values(H block) += w h_values (h pattern order).
  void AddToH(double w, std::span<const double> h_values, std::span<double> values) const;
  void AddToH(double w, std::span<const double> h_values) { AddToH(w, h_values, values()); }
  // values(G and G^T blocks) += g_values (g pattern order); on zeroed values this writes them.
  void AddConstraintJacobian(std::span<const double> g_values, std::span<double> values) const;
  void AddConstraintJacobian(std::span<const double> g_values) { AddConstraintJacobian(g_values, values()); }
  // values(G and G^T blocks) = g_values: with the H block assigned too (SetTangent), every value
  // is written and none needs zeroing first.
  void SetConstraintJacobian(std::span<const double> g_values);

  // Factorization of the own values: fresh with partial pivoting, or reusing the last pivot
  // order (KluSolver::Refactor); false when singular. With Factorization::kBlocks both try the
  // block LU first, and KLU when it fails, unless the block LU factorized in place
  // (values_consumed()): then false, and the caller assembles the values again for KLU.
  bool Factor();
  bool Refactor();
  // Whether the last successful factorization is the block LU's.
  bool blocks_used() const { return blocks_ok_; }
  // Whether the last Factor or Refactor overwrote the values with factors (the block LU in
  // place, succeeded or not): they hold no matrix until assembled again, and must stay as they
  // are until the last Solve with these factors.
  bool values_consumed() const { return values_consumed_; }
  // rhs <- [x; y] for rhs = [b; c] with the last factorization; false if there is none. Const,
  // but it uses KLU's workspace: a system is solved on one thread at a time.
  bool Solve(Eigen::Ref<Eigen::VectorXd> rhs) const;
  // A Newton increment with the equilibrium rows scaled by s > 0 (the factorized matrix is
  // [s H', G^T; G, 0] for the unscaled tangent H'): for the residual r = [r_q; r_lambda], solves
  //   [s H', G^T; G, 0] [dq; s dlambda] = -[s r_q; r_lambda]
  // and returns dx = [dq; dlambda]. False as Solve.
  bool SolveScaled(double s, const Eigen::Ref<const Eigen::VectorXd>& r, Eigen::Ref<Eigen::VectorXd> dx) const;

 private:
  KluSolver& Klu();

  Index n_, m_;
  RowScaling scaling_;
  CscPattern padding_;  // explicit zeros for the block LU (kBlocks), zeroed before each factorization
  BlockSystem system_;
  std::vector<double> values_;       // allocated on first use
  std::unique_ptr<KluSolver> klu_;   // analysed on the first factorization
  std::unique_ptr<BlockLu> blocks_;  // kBlocks: analysed with the pattern
  bool use_blocks_;                  // kBlocks and the block LU has not failed
  bool blocks_ok_ = false;           // the last factorization is the block LU's
  bool values_consumed_ = false;     // the last factorization overwrote the values
  bool TryBlocks();
};

}  // namespace ancf
