// KLU wrapper (see klu_solver.hpp).
#include "engine/linalg/klu_solver.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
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

// The memory of one solver's numerical factorizations. A fresh factorization (the first, or a
// refactorization whose pivots degraded) makes KLU free the old numeric object and allocate a new
// one of nearly the same block sizes; through SuiteSparse's allocator hooks those blocks are kept
// here and handed out again, so that re-pivoting during a run does not allocate. Blocks are
// retained until the solver is destroyed (about the size of one factorization).
class Arena {
 public:
  Arena() {
    live_.reserve(kReserved);
    spare_.reserve(kReserved);
  }
  ~Arena() {
    for (const Block& b : live_) std::free(b.p);
    for (const Block& b : spare_) std::free(b.p);
  }
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  void* Malloc(std::size_t n) {
    // The smallest spare block that holds n bytes.
    std::size_t best = spare_.size();
    for (std::size_t i = 0; i < spare_.size(); ++i) {
      if (spare_[i].capacity >= n && (best == spare_.size() || spare_[i].capacity < spare_[best].capacity)) best = i;
    }
    Block b{nullptr, n};
    if (best < spare_.size()) {
      b = spare_[best];
      spare_[best] = spare_.back();
      spare_.pop_back();
    } else {
      b.p = std::malloc(n);
      if (!b.p) return nullptr;
    }
    live_.push_back(b);
    return b.p;
  }
  void* Realloc(void* p, std::size_t n) {
    if (!p) return Malloc(n);
    const std::size_t i = Find(p);
    if (i == live_.size()) return std::realloc(p, n);  // not from this arena
    if (live_[i].capacity >= n) return p;
    void* q = Malloc(n);
    if (!q) return nullptr;  // p stays valid, as with realloc
    std::memcpy(q, p, live_[i].capacity);
    Free(p);
    return q;
  }
  void Free(void* p) {
    if (!p) return;
    const std::size_t i = Find(p);
    if (i == live_.size()) {
      std::free(p);  // not from this arena
      return;
    }
    spare_.push_back(live_[i]);
    live_[i] = live_.back();
    live_.pop_back();
  }

 private:
  // Room for the blocks of a factorization without growing the lists (KLU allocates about 20
  // arrays plus a few per diagonal block of its block triangular form).
  static constexpr std::size_t kReserved = 256;
  struct Block {
    void* p;
    std::size_t capacity;  // [bytes]
  };
  std::size_t Find(void* p) const {
    for (std::size_t i = live_.size(); i-- > 0;) {
      if (live_[i].p == p) return i;
    }
    return live_.size();
  }
  std::vector<Block> live_, spare_;
};

// The arena of the KLU call running on this thread (none: the C allocator).
thread_local Arena* active_arena = nullptr;

void* ArenaMalloc(std::size_t n) { return active_arena ? active_arena->Malloc(n) : std::malloc(n); }
void* ArenaCalloc(std::size_t count, std::size_t size) {
  if (!active_arena) return std::calloc(count, size);
  if (size != 0 && count > std::numeric_limits<std::size_t>::max() / size) return nullptr;
  void* p = active_arena->Malloc(count * size);
  if (p) std::memset(p, 0, count * size);
  return p;
}
void* ArenaRealloc(void* p, std::size_t n) { return active_arena ? active_arena->Realloc(p, n) : std::realloc(p, n); }
void ArenaFree(void* p) {
  if (active_arena) {
    active_arena->Free(p);
  } else {
    std::free(p);
  }
}

// The hooks are installed once, before the first KLU call of the process; outside an arena they
// are the C allocator.
void InstallArenaHooks() {
  static std::once_flag once;
  std::call_once(once, [] {
    SuiteSparse_config.malloc_func = ArenaMalloc;
    SuiteSparse_config.calloc_func = ArenaCalloc;
    SuiteSparse_config.realloc_func = ArenaRealloc;
    SuiteSparse_config.free_func = ArenaFree;
  });
}

// KLU's numerical calls allocate from the arena while this lives.
class ArenaScope {
 public:
  explicit ArenaScope(Arena& arena) : previous_(active_arena) { active_arena = &arena; }
  ~ArenaScope() { active_arena = previous_; }
  ArenaScope(const ArenaScope&) = delete;
  ArenaScope& operator=(const ArenaScope&) = delete;

 private:
  Arena* previous_;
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

  KluImpl(const CscPattern& p, RowScaling scaling)
      : n_(static_cast<Int>(p.rows)),
        colptr_(p.colptr.begin(), p.colptr.end()),
        rowind_(p.rowind.begin(), p.rowind.end()) {
    InstallArenaHooks();
    Api::Defaults(&common_);
    if (scaling == RowScaling::kNone) common_.scale = -1;
    symbolic_ = Api::Analyze(n_, colptr_.data(), rowind_.data(), &common_);
    if (!symbolic_) throw std::runtime_error("KLU analysis of the sparse pattern failed");
  }
  ~KluImpl() override {
    const ArenaScope scope(arena_);
    if (numeric_) Api::FreeNumeric(&numeric_, &common_);
    if (symbolic_) Api::FreeSymbolic(&symbolic_, &common_);
  }
  KluImpl(const KluImpl&) = delete;
  KluImpl& operator=(const KluImpl&) = delete;

  bool Factor(double* values) override {
    const ArenaScope scope(arena_);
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
  Arena arena_;  // declared before the KLU objects it holds the numeric blocks of
  typename Api::Common common_;
  typename Api::Symbolic* symbolic_ = nullptr;
  typename Api::Numeric* numeric_ = nullptr;
};

}  // namespace

KluSolver::KluSolver(const CscPattern& pattern, RowScaling scaling) : rows_(pattern.rows), nnz_(pattern.nnz()) {
  // 32-bit indices whenever they suffice: the factors are smaller and the solve, which streams
  // them, is about a third faster on large models than with 64-bit indices.
  constexpr Index kMax32 = std::numeric_limits<int>::max();
  if (pattern.rows <= kMax32 && pattern.nnz() <= kMax32) {
    impl_ = new KluImpl<Klu32>(pattern, scaling);
  } else {
    impl_ = new KluImpl<Klu64>(pattern, scaling);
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
