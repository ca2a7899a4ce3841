// RAII wrappers around SUNDIALS 6.4 objects.
#include "engine/sundials/sundials.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <span>
#include <stdexcept>

#include <kinsol/kinsol.h>

#include "engine/linalg/klu_solver.hpp"

namespace ancf::sundials {

Context::Context() {
  if (SUNContext_Create(nullptr, &ctx_) != 0 || ctx_ == nullptr) throw std::runtime_error("SUNContext_Create failed");
}

Context::~Context() { SUNContext_Free(&ctx_); }

Vector MakeVector(Index n, const Context& ctx) {
  Vector v(N_VNew_Serial(n, ctx));
  if (!v) throw std::runtime_error("N_VNew_Serial failed");
  N_VConst(0.0, v.get());
  return v;
}

namespace {

// The content of a values matrix.
struct ValuesContent {
  std::span<double> values;
  bool zero;  // SUNDIALS' zero request clears the values
};

ValuesContent& ValuesOf(SUNMatrix A) { return *static_cast<ValuesContent*>(A->content); }

SUNMatrix_ID ValuesId(SUNMatrix) { return SUNMATRIX_CUSTOM; }

int ValuesZero(SUNMatrix A) {
  ValuesContent& c = ValuesOf(A);
  if (c.zero) std::fill(c.values.begin(), c.values.end(), 0.0);
  return SUNMAT_SUCCESS;
}

void ValuesDestroy(SUNMatrix A) {
  if (!A) return;
  delete static_cast<ValuesContent*>(A->content);
  A->content = nullptr;
  SUNMatFreeEmpty(A);
}

}  // namespace

Matrix MakeValuesMatrix(std::span<double> values, bool zero, const Context& ctx) {
  Matrix A(SUNMatNewEmpty(ctx));
  if (!A) throw std::runtime_error("SUNMatNewEmpty failed");
  A->content = new ValuesContent{values, zero};
  A->ops->getid = ValuesId;
  A->ops->zero = ValuesZero;
  A->ops->destroy = ValuesDestroy;
  return A;
}

std::span<double> Values(SUNMatrix A) { return ValuesOf(A).values; }

namespace {

// The content of the KLU linear solver: the engine's KluSolver on the matrix's fixed pattern,
// whether the next setup must choose fresh pivots (after SUNDIALS' initialize), and the flag of
// the last call.
struct KluContent {
  KluSolver klu;
  bool fresh = true;
  sunindextype last_flag = SUNLS_SUCCESS;
};

KluContent& ContentOf(SUNLinearSolver S) { return *static_cast<KluContent*>(S->content); }

SUNLinearSolver_Type KluType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID KluId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

int KluInitialize(SUNLinearSolver S) {
  KluContent& c = ContentOf(S);
  c.fresh = true;
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

// A (near-)singular matrix is recoverable (a positive flag): the integrator retries with a
// smaller step, KINSOL reports it.
int KluSetup(SUNLinearSolver S, SUNMatrix A) {
  KluContent& c = ContentOf(S);
  const std::span<const double> values = Values(A);
  const bool ok = c.fresh ? c.klu.Factor(values) : c.klu.Refactor(values);
  c.fresh = !ok;
  c.last_flag = ok ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
  return static_cast<int>(c.last_flag);
}

int KluSolve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  KluContent& c = ContentOf(S);
  N_VScale(1.0, b, x);
  const bool ok = c.klu.Solve(AsEigen(x));
  c.last_flag = ok ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_REC;
  return static_cast<int>(c.last_flag);
}

sunindextype KluLastFlag(SUNLinearSolver S) { return ContentOf(S).last_flag; }

int KluFree(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete static_cast<KluContent*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

}  // namespace

LinearSolver MakeKlu(const CscPattern& pattern, const Context& ctx) {
  LinearSolver ls(SUNLinSolNewEmpty(ctx));
  if (!ls) throw std::runtime_error("SUNLinSolNewEmpty failed");
  ls->content = new KluContent{KluSolver(pattern)};
  ls->ops->gettype = KluType;
  ls->ops->getid = KluId;
  ls->ops->initialize = KluInitialize;
  ls->ops->setup = KluSetup;
  ls->ops->solve = KluSolve;
  ls->ops->lastflag = KluLastFlag;
  ls->ops->free = KluFree;
  return ls;
}

std::string KinsolFlagName(int flag) {
  // KINGetReturnFlagName of SUNDIALS 6.4 answers "NONE" for some codes (KIN_REPTD_SYSFUNC_ERR,
  // KIN_FIRST_SYSFUNC_ERR, ...): name every code of kinsol.h here, ask KINSOL for the rest.
  switch (flag) {
    case KIN_SUCCESS: return "KIN_SUCCESS";
    case KIN_INITIAL_GUESS_OK: return "KIN_INITIAL_GUESS_OK";
    case KIN_STEP_LT_STPTOL: return "KIN_STEP_LT_STPTOL";
    case KIN_WARNING: return "KIN_WARNING";
    case KIN_MEM_NULL: return "KIN_MEM_NULL";
    case KIN_ILL_INPUT: return "KIN_ILL_INPUT";
    case KIN_NO_MALLOC: return "KIN_NO_MALLOC";
    case KIN_MEM_FAIL: return "KIN_MEM_FAIL";
    case KIN_LINESEARCH_NONCONV: return "KIN_LINESEARCH_NONCONV";
    case KIN_MAXITER_REACHED: return "KIN_MAXITER_REACHED";
    case KIN_MXNEWT_5X_EXCEEDED: return "KIN_MXNEWT_5X_EXCEEDED";
    case KIN_LINESEARCH_BCFAIL: return "KIN_LINESEARCH_BCFAIL";
    case KIN_LINSOLV_NO_RECOVERY: return "KIN_LINSOLV_NO_RECOVERY";
    case KIN_LINIT_FAIL: return "KIN_LINIT_FAIL";
    case KIN_LSETUP_FAIL: return "KIN_LSETUP_FAIL";
    case KIN_LSOLVE_FAIL: return "KIN_LSOLVE_FAIL";
    case KIN_SYSFUNC_FAIL: return "KIN_SYSFUNC_FAIL";
    case KIN_FIRST_SYSFUNC_ERR: return "KIN_FIRST_SYSFUNC_ERR";
    case KIN_REPTD_SYSFUNC_ERR: return "KIN_REPTD_SYSFUNC_ERR";
    case KIN_VECTOROP_ERR: return "KIN_VECTOROP_ERR";
    case KIN_CONTEXT_ERR: return "KIN_CONTEXT_ERR";
    default: break;
  }
  std::unique_ptr<char, decltype(&std::free)> name(KINGetReturnFlagName(flag), &std::free);
  return name ? std::string(name.get()) : std::to_string(flag);
}

}  // namespace ancf::sundials
