// RAII ownership of SUNDIALS 6.4 objects (context, vectors, matrices, linear solvers, solver
// memory), return-flag names, and views of serial N_Vectors as Eigen vectors. Every SUNDIALS
// call of the engine goes through these; constructors throw std::runtime_error on a NULL return.
#pragma once

#include <memory>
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
// A CSC sparse matrix with the pattern's size and nonzeros.
Matrix MakeSparseMatrix(const CscPattern& pattern, const Context& ctx);
// KLU on that matrix.
LinearSolver MakeKlu(N_Vector y, SUNMatrix A, const Context& ctx);

// The data of a serial vector as an Eigen vector (no copy).
inline Eigen::Map<Eigen::VectorXd> AsEigen(N_Vector v) {
  return Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(v), N_VGetLength(v));
}

// Write the pattern arrays into a CSC SUNMatrix (SUNDIALS zeroes them before each Jacobian
// call) and zero its values.
void WritePattern(const CscPattern& pattern, SUNMatrix A);

// KINSOL's return-flag name ("KIN_SUCCESS", ...).
std::string KinsolFlagName(int flag);

}  // namespace ancf::sundials
