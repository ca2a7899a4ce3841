// RAII wrappers around SUNDIALS 6.4 objects.
#include "engine/sundials/sundials.hpp"

#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <kinsol/kinsol.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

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

Matrix MakeSparseMatrix(const CscPattern& pattern, const Context& ctx) {
  Matrix A(SUNSparseMatrix(pattern.rows, pattern.cols, std::max<Index>(pattern.nnz(), 1), CSC_MAT, ctx));
  if (!A) throw std::runtime_error("SUNSparseMatrix failed");
  WritePattern(pattern, A.get());
  return A;
}

LinearSolver MakeKlu(N_Vector y, SUNMatrix A, const Context& ctx) {
  LinearSolver ls(SUNLinSol_KLU(y, A, ctx));
  if (!ls) throw std::runtime_error("SUNLinSol_KLU failed");
  return ls;
}

void WritePattern(const CscPattern& pattern, SUNMatrix A) {
  std::memcpy(SUNSparseMatrix_IndexPointers(A), pattern.colptr.data(), pattern.colptr.size() * sizeof(Index));
  std::memcpy(SUNSparseMatrix_IndexValues(A), pattern.rowind.data(), pattern.rowind.size() * sizeof(Index));
  std::memset(SUNSparseMatrix_Data(A), 0, static_cast<std::size_t>(SUNSparseMatrix_NNZ(A)) * sizeof(double));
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
