// Sparse LU with SuiteSparse KLU (64-bit API, klu_l_*) on a fixed CSC pattern: the symbolic
// analysis is done once per pattern, each Factor() is numerical only (a fresh factorization with
// pivoting; Refactor() reuses the pivot order when the values changed moderately).
#pragma once

#include <span>

#include <Eigen/Core>

#include "engine/assembly/pattern.hpp"

namespace ancf {

class KluSolver {
 public:
  // Analyses the pattern (kept by reference: it must outlive the solver).
  explicit KluSolver(const CscPattern& pattern);
  ~KluSolver();
  KluSolver(const KluSolver&) = delete;
  KluSolver& operator=(const KluSolver&) = delete;

  // Numerical factorization with partial pivoting; false when the matrix is singular.
  bool Factor(std::span<const double> values);
  // Numerical factorization reusing the last pivot order (after a successful Factor).
  bool Refactor(std::span<const double> values);
  // Reciprocal condition estimate of the last factorization (klu_rcond: cheap, pessimistic).
  double rcond() const;
  // rhs <- A^-1 rhs with the last factorization; false if none.
  bool Solve(Eigen::Ref<Eigen::VectorXd> rhs) const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace ancf
