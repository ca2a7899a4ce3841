// KLU wrapper (see klu_solver.hpp).
#include "engine/linalg/klu_solver.hpp"

#include <stdexcept>

#include <klu.h>

namespace ancf {

struct KluSolver::Impl {
  const CscPattern& pattern;
  klu_l_common common;
  klu_l_symbolic* symbolic = nullptr;
  klu_l_numeric* numeric = nullptr;
  std::vector<double> values;  // copy of the last factored values (KLU reads them in place)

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
};

KluSolver::KluSolver(const CscPattern& pattern) : impl_(new Impl(pattern)) {}

KluSolver::~KluSolver() { delete impl_; }

bool KluSolver::Factor(std::span<const double> values) {
  Impl& s = *impl_;
  if (s.numeric) klu_l_free_numeric(&s.numeric, &s.common);
  s.values.assign(values.begin(), values.end());
  s.numeric = klu_l_factor(const_cast<Index*>(s.pattern.colptr.data()), const_cast<Index*>(s.pattern.rowind.data()),
                           s.values.data(), s.symbolic, &s.common);
  return s.numeric != nullptr && s.common.status == KLU_OK;
}

bool KluSolver::Refactor(std::span<const double> values) {
  Impl& s = *impl_;
  if (!s.numeric) return Factor(values);
  s.values.assign(values.begin(), values.end());
  return klu_l_refactor(const_cast<Index*>(s.pattern.colptr.data()), const_cast<Index*>(s.pattern.rowind.data()),
                        s.values.data(), s.symbolic, s.numeric, &s.common) == 1 &&
         s.common.status == KLU_OK;
}

double KluSolver::rcond() const {
  Impl& s = *impl_;
  if (!s.numeric) return 0.0;
  klu_l_rcond(s.symbolic, s.numeric, &s.common);
  return s.common.rcond;
}

bool KluSolver::Solve(Eigen::Ref<Eigen::VectorXd> rhs) const {
  Impl& s = *impl_;
  if (!s.numeric) return false;
  return klu_l_solve(s.symbolic, s.numeric, rhs.size(), 1, rhs.data(), &s.common) == 1;
}

}  // namespace ancf
