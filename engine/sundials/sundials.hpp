// RAII ownership of SUNDIALS 6.4 objects (context, vectors, matrices, linear solvers, solver
// memory), return-flag names, and views of serial N_Vectors as Eigen vectors. Every SUNDIALS
// call of the engine goes through these; constructors throw std::runtime_error on a NULL return.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <type_traits>

#include <Eigen/Core>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "engine/linalg/pattern.hpp"

namespace ancf::sundials {

static_assert(sizeof(sunindextype) == sizeof(Index), "SUNDIALS must use 64-bit indices (SUNDIALS_INT64_T)");

class Context {
 public:
  Context();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  operator SUNContext() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

struct VectorDeleter {
  void operator()(std::remove_pointer_t<N_Vector>* v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(std::remove_pointer_t<SUNMatrix>* m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(std::remove_pointer_t<SUNLinearSolver>* s) const { SUNLinSolFree(s); }
};
using Vector = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using Matrix = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolver = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;

// A serial vector of length n, zero-initialized.
Vector MakeVector(Index n, const Context& ctx);
// The matrix of a sparse Jacobian: the caller's values in the order of the linear solver's pattern
// (the array must outlive the matrix). SUNDIALS asks to zero it before each Jacobian evaluation:
// with zero the values are cleared, without (for Jacobians that assign every value) nothing is
// done. The Jacobian callback writes into Values(A).
Matrix MakeValuesMatrix(std::span<double> values, bool zero, const Context& ctx);
std::span<double> Values(SUNMatrix A);
// A direct linear solver for values matrices of this pattern: the engine's KluSolver (KLU's 32-bit
// API when the pattern fits, refactorization with the kept pivots unless they degrade, no
// allocation after the first factorization) behind SUNDIALS' linear-solver interface.
LinearSolver MakeKlu(const CscPattern& pattern, const Context& ctx);

// The data of a serial vector as an Eigen vector (no copy).
inline Eigen::Map<Eigen::VectorXd> AsEigen(N_Vector v) {
  return Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(v), N_VGetLength(v));
}

// KINSOL's return-flag name ("KIN_SUCCESS", ...).
std::string KinsolFlagName(int flag);

}  // namespace ancf::sundials
