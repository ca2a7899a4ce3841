// Projection of q and v onto the constraint manifold and the KKT solve for a and lambda.
#include "engine/dynamics/initial_conditions.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/SparseCholesky>

#include "engine/assembly/constraint_rank.hpp"
#include "engine/base/format.hpp"
#include "engine/linalg/klu_solver.hpp"

namespace ancf {
namespace {

SparseMatrix ConstraintJacobian(const Assembly& assembly, const Instant& at, const Eigen::VectorXd& q) {
  std::vector<double> g(static_cast<std::size_t>(assembly.g_pattern().nnz()));
  assembly.CalcConstraintJacobian(at, q, g);
  return SparseMatrix(View(assembly.g_pattern(), g));
}

// Minimum-norm correction G^T (G G^T)^-1 r.
Eigen::VectorXd MinimumNormCorrection(const SparseMatrix& G, const Eigen::VectorXd& r) {
  const SparseMatrix GGt = G * G.transpose();
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(GGt);
  if (ldlt.info() != Eigen::Success) throw std::invalid_argument("initial conditions: G G^T is singular (redundant constraints)");
  return G.transpose() * ldlt.solve(r);
}

}  // namespace

bool SolveAccelerations(const Assembly& assembly, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                        Eigen::VectorXd& a, Eigen::VectorXd& lambda) {
  const int n = assembly.num_q(), m = assembly.num_lambda();
  const Instant at{t, 1.0};
  const BlockSystem kkt(n + m, {{&assembly.qq_pattern(), 0, 0, false},
                                {&assembly.g_pattern(), n, 0, false},
                                {&assembly.g_pattern(), 0, n, true}});
  std::vector<double> values(static_cast<std::size_t>(kkt.pattern().nnz()), 0.0);
  std::vector<double> g(static_cast<std::size_t>(assembly.g_pattern().nnz()));
  assembly.CalcConstraintJacobian(at, q, g);
  kkt.Scatter(0, 1.0, assembly.mass_values(), values);
  kkt.Scatter(1, 1.0, g, values);
  kkt.Scatter(2, 1.0, g, values);
  Eigen::VectorXd rhs(n + m);
  bool ok = assembly.CalcForces(at, q, v, rhs.head(n));
  if (m > 0) {
    Eigen::VectorXd gamma(m);
    assembly.CalcGamma(at, q, v, gamma);
    rhs.tail(m) = gamma;
  }
  KluSolver klu(kkt.pattern());
  if (!ok || !klu.Factor(values) || !klu.Solve(rhs) || !rhs.allFinite()) return false;
  a = rhs.head(n);
  lambda = rhs.tail(m);
  return true;
}

State ConsistentState(const Assembly& assembly, double t0, const Eigen::VectorXd& q_in, const Eigen::VectorXd& v_in,
                      const InitialConditionSettings& settings) {
  const int m = assembly.num_lambda();
  const Instant at{t0, 1.0};
  State s;
  s.t = t0;
  s.q = q_in;
  s.v = v_in;
  if (m > 0) {
    CheckConstraintRank(assembly, at, s.q);
    // Positions: Gauss-Newton with minimum-norm steps.
    Eigen::VectorXd phi(m);
    assembly.CalcPhi(at, s.q, phi);
    int iteration = 0;
    while (!(phi.cwiseAbs().maxCoeff() <= settings.tolerance)) {  // also leaves no NaN through
      if (++iteration > settings.max_iterations || !phi.allFinite()) {
        throw std::invalid_argument("initial conditions: the positions cannot satisfy the constraints (max |Phi| = " +
                                    FormatNumber(phi.cwiseAbs().maxCoeff()) + " after " +
                                    std::to_string(settings.max_iterations) + " projection iterations)");
      }
      s.q -= MinimumNormCorrection(ConstraintJacobian(assembly, at, s.q), phi);
      assembly.CalcPhi(at, s.q, phi);
    }
    // Velocities: remove the part violating G v + Phi_t = 0.
    Eigen::VectorXd phi_t(m);
    assembly.CalcPhiT(at, s.q, phi_t);
    const SparseMatrix G = ConstraintJacobian(assembly, at, s.q);
    s.v -= MinimumNormCorrection(G, G * s.v + phi_t);
  }
  if (!SolveAccelerations(assembly, t0, s.q, s.v, s.a, s.lambda)) {
    throw std::invalid_argument("initial conditions: the KKT matrix [M G^T; G 0] is singular or the forces are not finite");
  }
  return s;
}

}  // namespace ancf
