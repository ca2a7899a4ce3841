// Consistent initial values (docs/theory.md §6.6): from any given q and v,
//   1. positions: Gauss-Newton q <- q - G^T (G G^T)^-1 Phi(q) until |Phi| <= tolerance,
//   2. velocities: v <- v - G^T (G G^T)^-1 (G v + Phi_t),
//   3. accelerations and multipliers: [M G^T; G 0] [a; lambda] = [Q(t, q, v); gamma] (KLU),
// with G = Phi_q. Used by both integrators.
#pragma once

#include <Eigen/Core>

#include "engine/dynamics/trajectory.hpp"

namespace ancf {

// Absolute tolerance on max |Phi| of the projected positions [m or -] (default 1e-12) and the
// Gauss-Newton iteration limit.
struct InitialConditionSettings {
  double tolerance = 1e-12;
  int max_iterations = 20;
};

// Throws std::invalid_argument naming the reason when the constraints cannot be satisfied
// (redundant constraints, no convergence of the projection, singular KKT matrix).
State ConsistentState(const Assembly& assembly, double t0, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                      const InitialConditionSettings& settings = {});

// The accelerations and multipliers of step 3 for a given (t, q, v): [M G^T; G 0][a; lambda] =
// [Q; gamma]. Returns false when the KKT matrix is singular or a value is not finite.
bool SolveAccelerations(const Assembly& assembly, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                        Eigen::VectorXd& a, Eigen::VectorXd& lambda);

}  // namespace ancf
