// Projection of q and v onto the constraint manifold and the KKT solve for a and lambda.
#include "engine/dynamics/initial_conditions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/SparseCholesky>

#include "engine/assembly/constraint_rank.hpp"
#include "engine/assembly/equation_of_motion.hpp"
#include "engine/assembly/scales.hpp"
#include "engine/base/format.hpp"
#include "engine/linalg/kkt_system.hpp"
#include "engine/model/dofs.hpp"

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

// Step 0: every equation within kStartTolerance (times the model's length when it acts on
// positions) at the start.
void CheckStart(const Assembly& assembly, const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& phi) {
  const double length = Scales(assembly).length;
  const auto& constraints = assembly.model().constraints();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const Constraint& con = *constraints[c];
    // An equation is a length when its row of Phi_q has an entry on a position coordinate.
    Eigen::MatrixXd G(con.size(), static_cast<Eigen::Index>(con.dofs().size()));
    Eigen::VectorXd x(static_cast<Eigen::Index>(con.dofs().size()));
    for (std::size_t k = 0; k < con.dofs().size(); ++k) x(static_cast<Eigen::Index>(k)) = q(con.dofs()[k]);
    con.CalcJacobian(x, at, G);
    for (int r = 0; r < con.size(); ++r) {
      bool length_row = false;
      for (std::size_t k = 0; k < con.dofs().size(); ++k) {
        length_row = length_row || (con.dofs()[k] % kNodeDofs < 3 && G(r, static_cast<Eigen::Index>(k)) != 0.0);
      }
      const double violation = phi(assembly.constraint_offset(static_cast<int>(c)) + r);
      if (std::abs(violation) <= kStartTolerance * (length_row ? length : 1.0)) continue;
      throw std::invalid_argument(assembly.model().ConstraintName(static_cast<int>(c)) +
                                  " is violated at t0 = " + FormatNumber(at.t) + " s: equation " + std::to_string(r) +
                                  " is off by " + FormatNumber(violation) + (length_row ? " m" : " rad") +
                                  "; fix the geometry, or set analysis.assemble = true to move the start to the "
                                  "nearest consistent configuration");
    }
  }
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
                      const InitialConditionSettings& settings, StartCorrection* correction) {
  const int n = assembly.num_q(), m = assembly.num_lambda();
  const Instant at{t0, 1.0};
  State s;
  s.t = t0;
  s.q = q_in;
  s.v = v_in;
  StartCorrection change;
  if (m > 0) {
    CheckConstraintRank(assembly, at, s.q);
    Eigen::VectorXd phi(m);
    assembly.CalcPhi(at, s.q, phi);
    if (!settings.assemble) CheckStart(assembly, at, s.q, phi);
    // Positions: Gauss-Newton with minimum-norm steps.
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
    for (int node = 0; node < n / kNodeDofs; ++node) {
      change.position_move = std::max(change.position_move, (s.q - q_in).segment<3>(NodeDof(node, kPosition)).norm());
    }
    // Velocities: the least change in the mass metric that satisfies G v + Phi_t = 0, from
    // [M G^T; G 0] [dv; mu] = [0; -(G v + Phi_t)].
    Eigen::VectorXd phi_t(m);
    assembly.CalcPhiT(at, s.q, phi_t);
    const SparseMatrix G = ConstraintJacobian(assembly, at, s.q);
    const Eigen::VectorXd residual = G * s.v + phi_t;
    if (residual.cwiseAbs().maxCoeff() > 0.0) {
      EquationOfMotion eom(assembly);
      KktSystem kkt(assembly.qq_pattern(), assembly.g_pattern());
      eom.EvaluateConstraintJacobian(at, s.q);
      assembly.AssignMass(1.0, kkt.H());
      kkt.AddConstraintJacobian(eom.constraint_jacobian());
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + m);
      rhs.tail(m) = -residual;
      if (!kkt.Factor() || !kkt.Solve(rhs) || !rhs.allFinite()) {
        throw std::invalid_argument(
            "initial conditions: the KKT matrix [M G^T; G 0] of the velocity projection is "
            "singular");
      }
      s.v += rhs.head(n);
      for (int node = 0; node < n / kNodeDofs; ++node) {
        change.velocity_change = std::max(change.velocity_change, rhs.segment<3>(NodeDof(node, kPosition)).norm());
      }
    }
  }
  if (correction != nullptr) *correction = change;
  if (!SolveAccelerations(assembly, t0, s.q, s.v, s.a, s.lambda)) {
    throw std::invalid_argument(
        "initial conditions: the KKT matrix [M G^T; G 0] is singular or the forces are not finite");
  }
  return s;
}

}  // namespace ancf
