// Static equilibrium (docs/theory.md §9): unknowns u = [q, lambda],
//   R_q   = f_int(q) - s Q_ext(q, t) + Phi_q^T lambda = 0,
//   R_lam = Phi(q, t; s) = 0,
// solved by KINSOL (Newton, exact Jacobian every iteration, KLU) with the
// tangent [K + K_load + (Phi_q^T lambda)_q, Phi_q^T; Phi_q, 0]. The load factor s runs from 0 to
// 1 in load steps (external loads and prescribed motions scale with s); a failed step is bisected
// down to a minimum fraction, then the solve reports failure with what it reached: the load
// factor, KINSOL's flag (KIN_MAXITER_REACHED, KIN_REPTD_SYSFUNC_ERR for non-finite forces or an
// inverted element, KIN_LSETUP_FAIL for a singular tangent, ...) and the reason in words.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "engine/assembly/assembly.hpp"
#include "engine/base/solve_report.hpp"
#include "engine/base/stop.hpp"

namespace ancf {

struct StaticSettings {
  int load_steps = 10;                      // equal load increments to s = 1, >= 1
  double min_step_fraction = 1.0 / 1024.0;  // smallest increment of s after bisection, in (0, 1]
  int max_iterations = 50;                  // Newton iterations per load step, >= 1
  // Bounds of the whole solve: load-step attempts (KINSOL solves, the failed and bisected ones
  // included) [-], >= 1, default 10000; wall time [s], > 0, default none, counted from started
  // (default: the solve's own start; an executable gives its own start so that the model build
  // counts), checked before each attempt, as is the stop request (engine/base/stop.hpp).
  // Reaching either ends the solve as a failure (flags MAX_STEPS, MAX_SECONDS, INTERRUPTED) at
  // the last converged load factor.
  long max_steps = 10000;
  double max_seconds = std::numeric_limits<double>::infinity();
  Clock::time_point started{};
  // Relative tolerance on the scaled residual max-norm: |R_q|_inf <= tolerance * F_ref (F_ref
  // the model's reference force, at least 1e-4 of the largest element E A times X_ref / L, the
  // distance of the model from the origin in lengths when that is more than one; docs/theory.md §6.5) and
  // |Phi|_inf <= tolerance (m); KINSOL's fnormtol. Default 1e-10. A Newton iteration whose
  // scaled step falls below 1e-12 (round-off) is accepted when the scaled residual is below
  // 1e3 tolerance.
  double tolerance = 1e-10;
  double time = 0.0;  // time at which the load functions are evaluated [s]
  // KINSOL's backtracking line search on the scaled residual norm. Off by default: the slope
  // rows of ANCF elements are orders of magnitude stiffer than bending, so a good Newton step
  // often raises the residual norm and the line search stalls; load stepping with bisection is
  // the globalization instead.
  bool line_search = false;
};

// Throws std::invalid_argument naming a setting out of range.
void Validate(const StaticSettings& settings);

struct LoadStep {
  double load_factor = 0.0;    // s reached by this step
  long iterations = 0;         // Newton iterations of the step
  double residual_norm = 0.0;  // unscaled max-norm of [R_q, R_lam] at the end of the step
};

struct StaticResult {
  SolveReport report;
  double load_factor = 0.0;     // last converged load factor (1 on success)
  Eigen::VectorXd q;            // coordinates at the last converged load factor
  Eigen::VectorXd lambda;       // multipliers (constraint forces, N for position constraints)
  std::vector<LoadStep> steps;  // accepted steps
};

// Solves from the model's reference configuration (or q_start when given).
StaticResult SolveStatics(const Assembly& assembly, const StaticSettings& settings = {},
                          const Eigen::VectorXd* q_start = nullptr);

}  // namespace ancf
