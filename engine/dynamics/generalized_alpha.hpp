// Built-in constant-step integrator of the Newmark family for the index-3 DAE (docs/theory.md
// §8): M qdd + f(q, v) - Q + Phi_q^T lambda = 0, Phi(q, t) = 0.
//   newmark            beta, gamma (default 1/4, 1/2: the trapezoidal rule, the paper's choice)
//   hht                alpha in [-1/3, 0], gamma = (1 - 2 alpha)/2, beta = (1 - alpha)^2/4
//   generalized-alpha  Arnold & Bruls 2007 (Algorithm 1) with spectral radius rho_inf in [0, 1]
// Newton on the position increment with the analytic iteration matrix; the equilibrium rows are
// scaled by beta h^2 and the multiplier unknown by 1/(beta h^2) so the matrix condition does
// not grow like h^-2; KLU on a fixed pattern.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "engine/base/names.hpp"
#include "engine/dynamics/trajectory.hpp"

namespace ancf {

enum class AlphaScheme { kNewmark, kHht, kGeneralizedAlpha };

// When the Newton iteration matrix is formed and factorized:
//   full      every iteration (Newton's method)
//   per-step  at the first iteration of each step, kept for its other iterations (modified
//             Newton, as Chrono's HHT stepper with one Jacobian per step)
//   reuse     kept across steps while the iteration contracts fast enough; refreshed when the
//             step size changes, the contraction rate exceeds 0.3, or a step fails with the old
//             matrix (the step is then retried once with a fresh one)
enum class NewtonUpdate { kFull, kPerStep, kReuse };
inline constexpr std::array<Named<NewtonUpdate>, 3> kNewtonUpdateNames{
    {{NewtonUpdate::kFull, "full"}, {NewtonUpdate::kPerStep, "per-step"}, {NewtonUpdate::kReuse, "reuse"}}};
inline std::string_view ToString(NewtonUpdate update) { return NameOf(kNewtonUpdateNames, update); }
// Throws InvalidParameter(key) naming the value and the choices.
inline NewtonUpdate ParseNewtonUpdate(std::string_view name, std::string_view key = "newton") {
  return ValueNamed(kNewtonUpdateNames, name, key);
}

inline constexpr std::array<Named<AlphaScheme>, 3> kAlphaSchemeNames{
    {{AlphaScheme::kNewmark, "newmark"},
     {AlphaScheme::kHht, "hht"},
     {AlphaScheme::kGeneralizedAlpha, "generalized-alpha"}}};
inline std::string_view ToString(AlphaScheme scheme) { return NameOf(kAlphaSchemeNames, scheme); }
// Throws InvalidParameter(key) naming the value and the choices.
inline AlphaScheme ParseAlphaScheme(std::string_view name, std::string_view key = "scheme") {
  return ValueNamed(kAlphaSchemeNames, name, key);
}

struct GeneralizedAlphaSettings {
  AlphaScheme scheme = AlphaScheme::kGeneralizedAlpha;
  double dt = 1e-3;      // constant step h [s]
  double rho_inf = 0.8;  // generalized-alpha spectral radius at infinity [-], in [0, 1]
  double alpha = -0.1;   // HHT alpha [-], in [-1/3, 0]
  double beta = 0.25;    // Newmark beta [-]
  double gamma = 0.5;    // Newmark gamma [-]
  // Newton convergence: weighted RMS norm of the increments <= 1, with weights
  // 1 / (rtol |q_i| + atol_q_i) for the coordinates (atol_q = rtol * L_ref on positions [m],
  // rtol on slopes [-]) and 1 / (rtol |lambda_i| + atol_lambda) for the multipliers
  // (atol_lambda = rtol * F_ref [N]; L_ref, F_ref the model's reference scales,
  // docs/theory.md §6.5).
  double rtol = 1e-6;
  int max_iterations = 10;  // Newton iterations per step
  NewtonUpdate newton = NewtonUpdate::kPerStep;
  // Optional automatic halving of a step whose Newton iteration fails (off by default: the
  // failure is then reported with its time and residual).
  bool halve_on_failure = false;
  int max_halvings = 10;
};

// Throws std::invalid_argument naming a setting out of range.
void Validate(const GeneralizedAlphaSettings& settings);

// Integrate from consistent initial values (ConsistentState) to t_end with output at
// OutputTimes(dyn) (a step lands on every output time: the step is shortened to hit it). A step
// whose Newton iteration fails (flag NEWTON_FAIL), a non-finite value (NON_FINITE), an inverted
// element (FORCE_FAIL), a singular iteration matrix (SINGULAR), dyn.max_steps steps (MAX_STEPS)
// or dyn.max_seconds of wall time (MAX_SECONDS) ends the run with report.status = kFailed, the
// time reached and the reason; the samples computed so far are kept.
Trajectory IntegrateGeneralizedAlpha(const Assembly& assembly, const DynamicSettings& dyn,
                                     const GeneralizedAlphaSettings& settings, const SampleCallback& on_sample = {});

}  // namespace ancf
