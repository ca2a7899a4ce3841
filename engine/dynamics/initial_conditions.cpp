// Projection of q and v onto the constraint manifold and the KKT solve for a and lambda.
#include "engine/dynamics/initial_conditions.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/SparseCholesky>

#include "engine/assembly/constraint_rank.hpp"
#include "engine/assembly/equation_of_motion.hpp"
#include "engine/base/format.hpp"
#include "engine/linalg/kkt_system.hpp"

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
  if (ldlt.info() != Eigen::Success)
    throw std::invalid_argument("initial conditions: G G^T is singular (redundant constraints)");
  return G.transpose() * ldlt.solve(r);
}

}  // namespace

bool SolveAccelerations(const Assembly& assembly, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                        Eigen::VectorXd& a, Eigen::VectorXd& lambda) {
  const int n = assembly.num_q(), m = assembly.num_lambda();
  const Instant at{t, 1.0};
  // [M G^T; G 0]: the equation of motion's tangent with wM = 1 alone, G at the state.
  EquationOfMotion eom(assembly);
  KktSystem kkt(assembly.qq_pattern(), assembly.g_pattern());
  const bool ok = eom.Evaluate(at, q, v);
  eom.AddTangent(at, q, v, Eigen::VectorXd::Zero(m), 0.0, 0.0, 1.0, kkt.H());
  kkt.AddConstraintJacobian(eom.constraint_jacobian());
  // Right-hand side [Q; gamma].
  Eigen::VectorXd rhs(n + m);
  rhs.head(n) = eom.forces();
  if (m > 0) assembly.CalcGamma(at, q, v, rhs.tail(m));
  if (!ok || !kkt.Factor() || !kkt.Solve(rhs) || !rhs.allFinite()) return false;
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
    throw std::invalid_argument(
        "initial conditions: the KKT matrix [M G^T; G 0] is singular or the forces are not finite");
  }
  return s;
}

}  // namespace ancf
