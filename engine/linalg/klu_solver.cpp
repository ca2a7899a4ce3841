// KLU wrapper (see klu_solver.hpp).
#include "engine/linalg/klu_solver.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <klu.h>

namespace ancf {

struct KluSolver::Impl {
  const CscPattern& pattern;
  klu_l_common common;
  klu_l_symbolic* symbolic = nullptr;
  klu_l_numeric* numeric = nullptr;
  bool factored = false;  // the numeric object holds a complete factorization

  explicit Impl(const CscPattern& p) : pattern(p) {
    klu_l_defaults(&common);
    symbolic = klu_l_analyze(p.rows, const_cast<Index*>(p.colptr.data()), const_cast<Index*>(p.rowind.data()),
                             &common);
    if (!symbolic) throw std::runtime_error("klu_l_analyze failed");
  }
  ~Impl() {
    if (numeric) klu_l_free_numeric(&numeric, &common);
    if (symbolic) klu_l_free_symbolic(&symbolic, &common);
  }
  Index* colptr() const { return const_cast<Index*>(pattern.colptr.data()); }
  Index* rowind() const { return const_cast<Index*>(pattern.rowind.data()); }
};

KluSolver::KluSolver(const CscPattern& pattern) : impl_(new Impl(pattern)) {}

KluSolver::~KluSolver() { delete impl_; }

bool KluSolver::Factor(std::span<const double> values) {
  Impl& s = *impl_;
  if (static_cast<Index>(values.size()) != s.pattern.nnz()) return false;
  if (s.numeric) klu_l_free_numeric(&s.numeric, &s.common);
  // KLU reads the values during the call only.
  s.numeric = klu_l_factor(s.colptr(), s.rowind(), const_cast<double*>(values.data()), s.symbolic, &s.common);
  s.factored = s.numeric != nullptr && s.common.status == KLU_OK;
  return s.factored;
}

bool KluSolver::Refactor(std::span<const double> values) {
  Impl& s = *impl_;
  if (!s.factored) return Factor(values);
  if (static_cast<Index>(values.size()) != s.pattern.nnz()) return false;
  // Same pivots as the last Factor; a failure or a poor pivot (rcond below eps^(2/3), the test
  // SUNDIALS' KLU interface uses) falls back to a fresh factorization with pivoting.
  const bool ok = klu_l_refactor(s.colptr(), s.rowind(), const_cast<double*>(values.data()), s.symbolic, s.numeric,
                                 &s.common) == 1 &&
                  s.common.status == KLU_OK && klu_l_rcond(s.symbolic, s.numeric, &s.common) == 1 &&
                  s.common.rcond >= std::cbrt(std::numeric_limits<double>::epsilon() *
                                              std::numeric_limits<double>::epsilon());
  if (ok) return true;
  s.factored = false;
  return Factor(values);
}

bool KluSolver::Solve(Eigen::Ref<Eigen::VectorXd> rhs) const {
  Impl& s = *impl_;
  if (!s.factored || rhs.size() != s.pattern.rows) return false;
  return klu_l_solve(s.symbolic, s.numeric, rhs.size(), 1, rhs.data(), &s.common) == 1;
}

}  // namespace ancf
