// Sparse LU with SuiteSparse KLU on a fixed CSC pattern: the symbolic analysis is done once per
// pattern, each Factor() is numerical only (a fresh factorization with partial pivoting);
// Refactor() reuses the last pivot order and falls back to Factor() when that fails or its pivots
// degrade (rcond < eps^(2/3)). KLU's 32-bit API (klu_*) is used whenever the pattern fits it,
// the 64-bit one (klu_l_*) otherwise. After the first factorization nothing allocates: fresh
// pivots reuse the memory of the factorization they replace.
#pragma once

#include <cmath>
#include <span>

#include <Eigen/Core>

#include "engine/linalg/pattern.hpp"

namespace ancf {

// Row scaling before pivoting: each row divided by its largest entry (KLU's default), or none
// for a matrix whose rows are scaled by construction (KLU then also skips its pass over the
// values that computes the scale factors and checks the indices).
enum class RowScaling { kMax, kNone };

class KluSolver {
 public:
  // Analyses the pattern (its indices are copied).
  explicit KluSolver(const CscPattern& pattern, RowScaling scaling = RowScaling::kMax);
  ~KluSolver();
  KluSolver(const KluSolver&) = delete;
  KluSolver& operator=(const KluSolver&) = delete;

  // Numerical factorization with partial pivoting; false when the matrix is singular.
  bool Factor(std::span<const double> values);
  // Numerical factorization reusing the last pivot order (after a successful Factor).
  bool Refactor(std::span<const double> values);
  // rhs <- A^-1 rhs with the last factorization; false if none or the size is wrong.
  bool Solve(Eigen::Ref<Eigen::VectorXd> rhs) const;

  struct Impl;  // one implementation per index width (klu_solver.cpp)

 private:
  Index rows_;
  Index nnz_;
  Impl* impl_;
};

}  // namespace ancf
