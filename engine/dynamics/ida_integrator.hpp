// SUNDIALS IDA (variable-order, variable-step BDF) on the GGL index-2 residual (docs/theory.md
// §7): IDASetId (1 for q, v; 0 for lambda, mu), IDASetSuppressAlg, vector
// absolute tolerances per variable class, consistent initial values computed by the engine,
// dense LU for small systems and KLU with the analytic CSC Jacobian for large ones.
#pragma once

#include <array>
#include <limits>

#include "engine/base/names.hpp"
#include "engine/dynamics/trajectory.hpp"

namespace ancf {

struct IdaSettings {
  double rtol = 1e-6;  // relative tolerance [-]
  // Absolute tolerances; NaN = derived from the model's reference scales L_ref, V_ref, F_ref
  // (Scales, docs/theory.md §6.5): positions rtol L_ref [m], slopes rtol [-], velocities rtol
  // V_ref [m/s], slope rates rtol V_ref / L_ref [1/s], multipliers rtol F_ref [N], mu as
  // positions. The defaults are not tiny on purpose: lambda and mu enter IDA's
  // Newton test even when suppressed from the error test.
  double atol_position = std::numeric_limits<double>::quiet_NaN();
  double atol_slope = std::numeric_limits<double>::quiet_NaN();
  double atol_velocity = std::numeric_limits<double>::quiet_NaN();
  double atol_multiplier = std::numeric_limits<double>::quiet_NaN();
  // A single absolute tolerance for every variable when finite (overrides the four above).
  double atol = std::numeric_limits<double>::quiet_NaN();
  double max_step = 0.0;  // [s], 0 = no limit
  // Smallest step IDA may take [s], 0 = none (IDASetMinStep): a run whose error test or Newton
  // iteration would need a smaller step fails (IDA_ERR_FAIL, IDA_CONV_FAIL) instead of crawling.
  double min_step = 0.0;
  int max_order = 2;  // BDF order limit, 1..5 (2 = A-stable; docs/performance.md, section 5.2)
  // Newton iterations per step (IDASetMaxNonlinIters) [-], >= 1; default 4, IDA's own. The
  // steps of the whole run are bounded by DynamicSettings::max_steps.
  int max_iterations = 4;
  // IDASetDeltaCjLSetup: Jacobian reuse while cj changes by less than this fraction; 0 refactors
  // whenever cj changes (docs/theory.md §7.3: far fewer convergence failures on GGL).
  double delta_cj = 0.0;
  enum class LinearSolver { kAuto, kDense, kKlu };
  LinearSolver linear_solver = LinearSolver::kAuto;
  int dense_threshold = 120;       // kAuto: dense LU up to this many unknowns (2 n + 2 m), KLU above
  bool output_every_step = false;  // also sample at every internal step
  // Keep the rates of the beams' slope coordinates in IDA's local error test (a rigid body's
  // axis rates, its angular velocity, always are). Off by default (they get
  // id = 0, like the algebraic variables; their accuracy follows from the slopes, which stay in
  // the test, through q' = v): a beam released from rest vibrates, and resolving the slope rates
  // of those vibrations to rtol costs far more steps. Measured on the steel pendulum (4
  // elements, 0.5 s, rtol 1e-6): 60737 steps with them, 1585 without, tips 5e-4 m apart at
  // 0.5 s; docs/performance.md, section 5.2 has the IDA settings table.
  bool slope_rate_error_test = false;
};

inline constexpr std::array<Named<IdaSettings::LinearSolver>, 3> kIdaLinearSolverNames{
    {{IdaSettings::LinearSolver::kAuto, "auto"},
     {IdaSettings::LinearSolver::kDense, "dense"},
     {IdaSettings::LinearSolver::kKlu, "klu"}}};
inline std::string_view ToString(IdaSettings::LinearSolver solver) { return NameOf(kIdaLinearSolverNames, solver); }
// Throws InvalidParameter(key) naming the value and the choices.
inline IdaSettings::LinearSolver ParseIdaLinearSolver(std::string_view name, std::string_view key = "linear_solver") {
  return ValueNamed(kIdaLinearSolverNames, name, key);
}

// Throws InvalidParameter naming a setting out of range.
void Validate(const IdaSettings& settings);

// Integrate from consistent initial values to t_end with output at OutputTimes(dyn). An IDA
// failure (IDA_ERR_FAIL, IDA_CONV_FAIL, IDA_REP_RES_ERR for non-finite forces or an inverted
// element, IDA_LSETUP_FAIL for a singular iteration matrix, ...), dyn.max_steps steps
// (IDA_TOO_MUCH_WORK) or dyn.max_seconds (MAX_SECONDS) ends the run with report.status =
// kFailed, the flag name, the reason in words and the time reached; the samples so far are kept.
Trajectory IntegrateIda(const Assembly& assembly, const DynamicSettings& dyn, const IdaSettings& settings,
                        const SampleCallback& on_sample = {});

}  // namespace ancf
