// Sparse LU with SuiteSparse KLU (64-bit API, klu_l_*) on a fixed CSC pattern: the symbolic
// analysis is done once per pattern, each Factor() is numerical only (a fresh factorization with
// partial pivoting); Refactor() reuses the last pivot order and falls back to Factor() when that
// fails or its pivots degrade (rcond < eps^(2/3)).
#pragma once

#include <cmath>
#include <span>

#include <Eigen/Core>

#include "engine/assembly/pattern.hpp"

namespace ancf {

class KluSolver {
 public:
  // Analyses the pattern (kept by reference: it must outlive the solver).
  explicit KluSolver(const CscPattern& pattern);
  explicit KluSolver(CscPattern&&) = delete;
  ~KluSolver();
  KluSolver(const KluSolver&) = delete;
  KluSolver& operator=(const KluSolver&) = delete;

  // Numerical factorization with partial pivoting; false when the matrix is singular.
  bool Factor(std::span<const double> values);
  // Numerical factorization reusing the last pivot order (after a successful Factor).
  bool Refactor(std::span<const double> values);
  // rhs <- A^-1 rhs with the last factorization; false if none or the size is wrong.
  bool Solve(Eigen::Ref<Eigen::VectorXd> rhs) const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace ancf
