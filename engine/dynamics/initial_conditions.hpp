// Consistent initial values (docs/theory.md §6.6): from any given q and v,
//   0. the start check: an equation violated by more than kStartTolerance (times the model's
//      length for an equation on positions) is bad input unless the settings ask to assemble,
//   1. positions: Gauss-Newton q <- q - G^T (G G^T)^-1 Phi(q) until |Phi| <= tolerance,
//   2. velocities: the least change in the mass metric, [M G^T; G 0] [dv; mu] = [0; -(G v + Phi_t)],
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
  bool assemble = false;  // step 0: project a violated start instead of rejecting it
};

// Largest violation of the start that is projected without asking [m per m of model length, or
// rad]: the round-off of coordinates written with 7 digits.
inline constexpr double kStartTolerance = 1e-6;

// Throws std::invalid_argument naming the reason when the start is violated (step 0, naming the
// constraint, its equation and the violation in m or rad) or the constraints cannot be satisfied
// (redundant constraints, no convergence of the projection, singular KKT matrix). correction,
// when given, receives how much q and v changed.
State ConsistentState(const Assembly& assembly, double t0, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                      const InitialConditionSettings& settings = {}, StartCorrection* correction = nullptr);

// The accelerations and multipliers of step 3 for a given (t, q, v): [M G^T; G 0][a; lambda] =
// [Q; gamma]. Returns false when the KKT matrix is singular or a value is not finite.
bool SolveAccelerations(const Assembly& assembly, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                        Eigen::VectorXd& a, Eigen::VectorXd& lambda);

}  // namespace ancf
