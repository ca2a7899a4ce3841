// KLU wrapper (see klu_solver.hpp).
#include "engine/linalg/klu_solver.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <klu.h>

namespace ancf {
namespace {

// KLU's two index widths behind one set of names.
struct Klu32 {
  using Int = int;
  using Common = klu_common;
  using Symbolic = klu_symbolic;
  using Numeric = klu_numeric;
  static int Defaults(Common* c) { return klu_defaults(c); }
  static Symbolic* Analyze(Int n, Int* p, Int* i, Common* c) { return klu_analyze(n, p, i, c); }
  static Numeric* Factor(Int* p, Int* i, double* x, Symbolic* s, Common* c) { return klu_factor(p, i, x, s, c); }
  static int Refactor(Int* p, Int* i, double* x, Symbolic* s, Numeric* n, Common* c) {
    return klu_refactor(p, i, x, s, n, c);
  }
  static int Rcond(Symbolic* s, Numeric* n, Common* c) { return klu_rcond(s, n, c); }
  static int Solve(Symbolic* s, Numeric* n, Int d, Int nrhs, double* b, Common* c) {
    return klu_solve(s, n, d, nrhs, b, c);
  }
  static void FreeNumeric(Numeric** n, Common* c) { klu_free_numeric(n, c); }
  static void FreeSymbolic(Symbolic** s, Common* c) { klu_free_symbolic(s, c); }
};

struct Klu64 {
  using Int = SuiteSparse_long;
  using Common = klu_l_common;
  using Symbolic = klu_l_symbolic;
  using Numeric = klu_l_numeric;
  static Int Defaults(Common* c) { return klu_l_defaults(c); }
  static Symbolic* Analyze(Int n, Int* p, Int* i, Common* c) { return klu_l_analyze(n, p, i, c); }
  static Numeric* Factor(Int* p, Int* i, double* x, Symbolic* s, Common* c) { return klu_l_factor(p, i, x, s, c); }
  static Int Refactor(Int* p, Int* i, double* x, Symbolic* s, Numeric* n, Common* c) {
    return klu_l_refactor(p, i, x, s, n, c);
  }
  static Int Rcond(Symbolic* s, Numeric* n, Common* c) { return klu_l_rcond(s, n, c); }
  static Int Solve(Symbolic* s, Numeric* n, Int d, Int nrhs, double* b, Common* c) {
    return klu_l_solve(s, n, d, nrhs, b, c);
  }
  static void FreeNumeric(Numeric** n, Common* c) { klu_l_free_numeric(n, c); }
  static void FreeSymbolic(Symbolic** s, Common* c) { klu_l_free_symbolic(s, c); }
};

}  // namespace

struct KluSolver::Impl {
  virtual ~Impl() = default;
  virtual bool Factor(double* values) = 0;
  virtual bool Refactor(double* values) = 0;
  virtual bool Solve(double* rhs) = 0;
  bool factored = false;  // the numeric object holds a complete factorization
};

namespace {

template <class Api>
class KluImpl final : public KluSolver::Impl {
 public:
  using Int = typename Api::Int;

  explicit KluImpl(const CscPattern& p)
      : n_(static_cast<Int>(p.rows)),
        colptr_(p.colptr.begin(), p.colptr.end()),
        rowind_(p.rowind.begin(), p.rowind.end()) {
    Api::Defaults(&common_);
    symbolic_ = Api::Analyze(n_, colptr_.data(), rowind_.data(), &common_);
    if (!symbolic_) throw std::runtime_error("KLU analysis of the sparse pattern failed");
  }
  ~KluImpl() override {
    if (numeric_) Api::FreeNumeric(&numeric_, &common_);
    if (symbolic_) Api::FreeSymbolic(&symbolic_, &common_);
  }
  KluImpl(const KluImpl&) = delete;
  KluImpl& operator=(const KluImpl&) = delete;

  bool Factor(double* values) override {
    if (numeric_) Api::FreeNumeric(&numeric_, &common_);
    // KLU reads the values during the call only.
    numeric_ = Api::Factor(colptr_.data(), rowind_.data(), values, symbolic_, &common_);
    factored = numeric_ != nullptr && common_.status == KLU_OK;
    return factored;
  }
  bool Refactor(double* values) override {
    // Same pivots as the last Factor; a failure or a poor pivot (rcond below eps^(2/3), the test
    // SUNDIALS' KLU interface uses) falls back to a fresh factorization with pivoting.
    const bool ok =
        Api::Refactor(colptr_.data(), rowind_.data(), values, symbolic_, numeric_, &common_) == 1 &&
        common_.status == KLU_OK && Api::Rcond(symbolic_, numeric_, &common_) == 1 &&
        common_.rcond >= std::cbrt(std::numeric_limits<double>::epsilon() * std::numeric_limits<double>::epsilon());
    if (ok) return true;
    factored = false;
    return Factor(values);
  }
  bool Solve(double* rhs) override { return Api::Solve(symbolic_, numeric_, n_, 1, rhs, &common_) == 1; }

 private:
  Int n_;
  std::vector<Int> colptr_, rowind_;
  typename Api::Common common_;
  typename Api::Symbolic* symbolic_ = nullptr;
  typename Api::Numeric* numeric_ = nullptr;
};

}  // namespace

KluSolver::KluSolver(const CscPattern& pattern) : rows_(pattern.rows), nnz_(pattern.nnz()) {
  // 32-bit indices whenever they suffice: the factors are smaller and the solve, which streams
  // them, is about a third faster on large models than with 64-bit indices.
  constexpr Index kMax32 = std::numeric_limits<int>::max();
  if (pattern.rows <= kMax32 && pattern.nnz() <= kMax32) {
    impl_ = new KluImpl<Klu32>(pattern);
  } else {
    impl_ = new KluImpl<Klu64>(pattern);
  }
}

KluSolver::~KluSolver() { delete impl_; }

bool KluSolver::Factor(std::span<const double> values) {
  if (static_cast<Index>(values.size()) != nnz_) return false;
  return impl_->Factor(const_cast<double*>(values.data()));
}

bool KluSolver::Refactor(std::span<const double> values) {
  if (!impl_->factored) return Factor(values);
  if (static_cast<Index>(values.size()) != nnz_) return false;
  return impl_->Refactor(const_cast<double*>(values.data()));
}

bool KluSolver::Solve(Eigen::Ref<Eigen::VectorXd> rhs) const {
  if (!impl_->factored || rhs.size() != rows_) return false;
  return impl_->Solve(rhs.data());
}

}  // namespace ancf
