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
  std::unique_ptr<char, decltype(&std::free)> name(KINGetReturnFlagName(flag), &std::free);
  return name ? std::string(name.get()) : std::to_string(flag);
}

}  // namespace ancf::sundials
