// Constant-step Newmark / HHT / generalized-alpha integration of the index-3 DAE
//   M qdd - Q(t, q, v) + Phi_q^T lambda = 0,   Phi(q, t) = 0
// (docs/theory.md §8). All three schemes share the Newmark formulas for an
// acceleration-like variable a,
//   q_{n+1} = q_n + h v_n + h^2 [(1/2 - beta) a_n + beta a_{n+1}],
//   v_{n+1} = v_n + h [(1 - gamma) a_n + gamma a_{n+1}],
//   (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) qdd_{n+1} + alpha_f qdd_n,
// with alpha_m = alpha_f = 0 (a = qdd) for Newmark and HHT. Equilibrium at t_{n+1}:
//   w_M M qdd_{n+1} + [Phi_q^T lambda - Q]_{n+1} + w_H [Phi_q^T lambda - Q]_n = 0,
// w_M = 1, w_H = 0 except HHT (forces averaged, the equation divided by 1 + alpha):
// w_M = 1/(1 + alpha), w_H = -alpha/(1 + alpha) (Negrut et al., J. Comput. Nonlinear Dyn. 2
// (2007) 73-85). Generalized-alpha is Algorithm 1 of Arnold & Bruls, Multibody Syst. Dyn. 18
// (2007) 185-202: alpha_m = (2 rho - 1)/(rho + 1), alpha_f = rho/(rho + 1),
// gamma = 1/2 + alpha_f - alpha_m, beta = (gamma + 1/2)^2 / 4.
// Newton on the position increment dq with q += dq, v += gamma' dq, qdd += beta' dq
// (gamma' = gamma/(beta h), beta' = (1 - alpha_m)/((1 - alpha_f) beta h^2)); the iteration
// matrix [S_t G^T; G 0], S_t = w_M beta' M + gamma' C_t + K_t + (G^T lambda)_q, is used with the
// equilibrium rows scaled by s = beta h^2 and the multiplier unknown dlambda~ = s dlambda
// (Bottasso, Bauchau & Cardona, SIAM J. Sci. Comput. 29 (2007) 397-414), so s S_t = O(1).
#include "engine/dynamics/generalized_alpha.hpp"
#include "engine/base/errors.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/assembly/equation_of_motion.hpp"
#include "engine/assembly/scales.hpp"
#include "engine/base/format.hpp"
#include "engine/dynamics/initial_conditions.hpp"
#include "engine/linalg/kkt_system.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

// Consecutive successful steps after which a halved nominal step is doubled again (Chrono's
// HHT stepper uses 5, docs/theory.md §8.6).
constexpr int kStepsBeforeDoubling = 5;
// Contraction rate of a kept Newton matrix above which it is formed again [-]: within the
// range IDA uses for its own Jacobian refresh; not tuned further (reuse is not the default,
// and per-step forms a matrix at every step anyway).
constexpr double kRefreshRate = 0.3;
// Relative landing tolerance [-] (fixed 1e-6): when the time left to the next output time is
// <= (1 + kLandingFraction) times the nominal step, the step is exactly that time left (so no
// sliver step of round-off size is ever taken).
constexpr double kLandingFraction = 1e-6;

// The constants of one scheme (step-size independent).
struct Coefficients {
  double beta = 0.25;           // Newmark beta of the a-variable [-]
  double gamma = 0.5;           // Newmark gamma of the a-variable [-]
  double alpha_m = 0.0;         // generalized-alpha weight of a_n [-]
  double alpha_f = 0.0;         // generalized-alpha weight of qdd_n [-]
  double mass_weight = 1.0;     // w_M: factor of M qdd_{n+1} in the equilibrium [-]
  double history_weight = 0.0;  // w_H: factor of [Phi_q^T lambda - Q]_n in the equilibrium [-]
};

Coefficients MakeCoefficients(const GeneralizedAlphaSettings& settings) {
  Coefficients c;
  switch (settings.scheme) {
    // Newmark: the user's beta, gamma, equilibrium at t_{n+1}.
    case AlphaScheme::kNewmark:
      c.beta = settings.beta;
      c.gamma = settings.gamma;
      break;
    // HHT: beta, gamma from alpha, averaged forces, equation divided by 1 + alpha.
    case AlphaScheme::kHht:
      c.gamma = 0.5 * (1.0 - 2.0 * settings.alpha);
      c.beta = 0.25 * (1.0 - settings.alpha) * (1.0 - settings.alpha);
      c.mass_weight = 1.0 / (1.0 + settings.alpha);
      c.history_weight = -settings.alpha / (1.0 + settings.alpha);
      break;
    // Generalized-alpha (Chung & Hulbert parameters from rho_inf, Arnold & Bruls form).
    case AlphaScheme::kGeneralizedAlpha: {
      const double rho = settings.rho_inf;
      c.alpha_m = (2.0 * rho - 1.0) / (rho + 1.0);
      c.alpha_f = rho / (rho + 1.0);
      c.gamma = 0.5 + c.alpha_f - c.alpha_m;
      c.beta = 0.25 * (c.gamma + 0.5) * (c.gamma + 0.5);
      break;
    }
  }
  return c;
}

// Everything a step reads and writes, sized once before the time loop.
struct Workspace {
  int n;
  int m;
  // The equation of motion at the iterate (its forces and G = Phi_q) and the KKT system, without
  // KLU's row scaling: the equilibrium rows are scaled by beta h^2 already (s S_t = M + O(h)), a
  // pass over the values that cost 15 % of a slider-crank step.
  EquationOfMotion eom;
  KktSystem kkt;
  // Accepted state at t_n; history_n = [Phi_q^T lambda - Q]_n.
  Eigen::VectorXd q_n, v_n, qdd_n, a_n, lambda_n, history_n;
  // Newton iterate at t_{n+1}, its algorithmic acceleration and force history.
  Eigen::VectorXd q, v, qdd, a, lambda, history;
  // Residual [r_q (N); r_lambda (m)] and the Newton increment [dq; dlambda].
  Eigen::VectorXd r, dx;
  // Absolute increment tolerances atol_q [m or -] and atol_lambda [N].
  Eigen::VectorXd atol_q, atol_lambda;
  // The factorized iteration matrix: valid, for which step size [s], and the last measured
  // contraction rate of the iteration with it [-].
  bool matrix_valid = false;
  double matrix_h = 0.0;
  double rate = 0.0;

  explicit Workspace(const Assembly& assembly)
      : n(assembly.num_q()),
        m(assembly.num_lambda()),
        eom(assembly),
        kkt(assembly.qq_pattern(), assembly.g_pattern(), RowScaling::kNone, Factorization::kBlocks),
        q_n(n),
        v_n(n),
        qdd_n(n),
        a_n(n),
        lambda_n(m),
        history_n(n),
        q(n),
        v(n),
        qdd(n),
        a(n),
        lambda(m),
        history(n),
        r(n + m),
        dx(n + m),
        atol_q(n),
        atol_lambda(m) {}
};

enum class StepFailure { kNone, kForces, kNonFinite, kSingular, kNoConvergence };

struct StepResult {
  StepFailure failure = StepFailure::kNone;
  int iterations = 0;
  bool kept_matrix = false;  // some iteration solved with a matrix formed at an earlier one
  double increment_norm = std::numeric_limits<double>::quiet_NaN();  // WRMS of the last increment [-]
  double residual_norm = std::numeric_limits<double>::quiet_NaN();   // max |r| of the last residual, unscaled
};

// Forces at the iterate, G = Phi_q, and the unscaled residual
// r = [w_M M qdd - Q + G^T lambda + w_H history_n; Phi]; false when the forces cannot be
// evaluated (non-finite value or inverted element frame).
bool CalcResidual(const Coefficients& c, const Instant& at, Workspace& ws, IntegratorStats& stats) {
  ++stats.residual_evaluations;
  if (!ws.eom.Evaluate(at, ws.q, ws.v)) return false;
  ws.eom.CalcResidual(c.mass_weight, ws.qdd, ws.lambda, ws.r.head(ws.n), c.history_weight, &ws.history_n);
  if (ws.m > 0) ws.eom.assembly().CalcPhi(at, ws.q, ws.r.tail(ws.m));
  return true;
}

// Weighted RMS norm of an increment with weights 1 / (rtol |x_i| + atol_i) [-].
double WrmsNorm(const Eigen::Ref<const Eigen::VectorXd>& dx, const Eigen::VectorXd& x, double rtol,
                const Eigen::Ref<const Eigen::VectorXd>& atol) {
  if (dx.size() == 0) return 0.0;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < dx.size(); ++i) {
    const double w = dx(i) / (rtol * std::abs(x(i)) + atol(i));
    sum += w * w;
  }
  return std::sqrt(sum / static_cast<double>(dx.size()));
}

// One step from the accepted state (t_n, ws.*_n) to t_new = t_n + h [s]; on success the iterate
// vectors hold the new state (with a and history updated); on failure their values are
// meaningless and the accepted state is untouched.
// full_newton: a fresh matrix at every iteration whatever settings.newton says (the retry of a
// step that failed with a kept matrix).
StepResult TryStep(const Coefficients& c, const GeneralizedAlphaSettings& settings, double t_new, double h,
                   Workspace& ws, IntegratorStats& stats, bool full_newton = false) {
  const Instant at{t_new, 1.0};
  const int n = ws.n, m = ws.m;
  // Scaling s = beta h^2 [s^2] and the derivatives of v and qdd with respect to q.
  const double s = c.beta * h * h;
  const double dv_dq = c.gamma / (c.beta * h);
  const double dqdd_dq = (1.0 - c.alpha_m) / ((1.0 - c.alpha_f) * s);
  // Weights of the scaled iteration matrix s S_t = wM M + wC C_t + wK K_t.
  const double wK = s;
  const double wC = s * dv_dq;
  const double wM = s * c.mass_weight * dqdd_dq;
  StepResult result;

  // Predictor: qdd_{n+1} = qdd_n, lambda_{n+1} = lambda_n, then a, v, q from the scheme.
  ws.qdd = ws.qdd_n;
  ws.lambda = ws.lambda_n;
  ws.a = (ws.qdd_n - c.alpha_m * ws.a_n) / (1.0 - c.alpha_m);
  ws.v = ws.v_n + h * (1.0 - c.gamma) * ws.a_n + h * c.gamma * ws.a;
  ws.q = ws.q_n + h * ws.v_n + h * h * (0.5 - c.beta) * ws.a_n + h * h * c.beta * ws.a;

  // Newton: residual, matrix and factorization (fresh, or kept as settings.newton says),
  // increment, WRMS test.
  const bool modified = settings.newton != NewtonUpdate::kFull && !full_newton;
  double previous_norm = 0.0;
  for (int k = 1; k <= settings.max_iterations; ++k) {
    result.iterations = k;
    ++stats.newton_iterations;
    // Unscaled residual at the iterate.
    if (!CalcResidual(c, at, ws, stats)) {
      result.failure = StepFailure::kForces;
      return result;
    }
    result.residual_norm = ws.r.cwiseAbs().maxCoeff();
    if (!std::isfinite(result.residual_norm)) {
      result.failure = StepFailure::kNonFinite;
      return result;
    }
    const bool form =
        !modified || !ws.matrix_valid || ws.matrix_h != h || (settings.newton == NewtonUpdate::kPerStep && k == 1);
    if (form) {
      // KKT matrix [s S_t, G^T; G, 0]: the scaled coordinate block s S_t (the constraint
      // Hessian included) assigned straight into its block, G and G^T assigned (every value
      // written, nothing zeroed first), then the numerical factorization. The block LU
      // factorizes in place: when it fails, the matrix is assembled once more for KLU.
      ws.matrix_valid = false;
      for (int attempt = 1;; ++attempt) {
        ++stats.jacobian_evaluations;
        if (!ws.eom.SetTangent(at, ws.q, ws.v, ws.lambda, wK, wC, wM, ws.kkt.H())) {
          result.failure = StepFailure::kForces;
          return result;
        }
        ws.kkt.SetConstraintJacobian(ws.eom.constraint_jacobian());
        if (ws.kkt.Refactor()) break;
        if (attempt == 2 || !ws.kkt.values_consumed()) {
          result.failure = StepFailure::kSingular;
          return result;
        }
      }
      ws.matrix_valid = true;
      ws.matrix_h = h;
      ws.rate = 0.0;
    } else {
      result.kept_matrix = true;
    }
    // Increment: solve [s S_t, G^T; G, 0] [dq; s dlambda] = -[s r_q; r_lambda].
    if (!ws.kkt.SolveScaled(s, ws.r, ws.dx) || !ws.dx.allFinite()) {
      result.failure = StepFailure::kNonFinite;
      return result;
    }
    // Kinematic updates and the multiplier increment.
    ws.q += ws.dx.head(n);
    ws.v += dv_dq * ws.dx.head(n);
    ws.qdd += dqdd_dq * ws.dx.head(n);
    ws.lambda += ws.dx.tail(m);
    // Convergence: WRMS of dq and of dlambda, each <= 1.
    const double norm_q = WrmsNorm(ws.dx.head(n), ws.q, settings.rtol, ws.atol_q);
    double norm_lambda = 0.0;
    if (m > 0) {
      norm_lambda = WrmsNorm(ws.dx.tail(m), ws.lambda, settings.rtol, ws.atol_lambda);
    }
    result.increment_norm = std::max(norm_q, norm_lambda);
    if (!std::isfinite(result.increment_norm)) {
      result.failure = StepFailure::kNonFinite;
      return result;
    }
    // A kept matrix converges linearly with rate rho: the error left after an increment d is
    // about rho / (1 - rho) |d|, which is what must be <= 1 (as in IDA's Newton test). A rate
    // above kRefreshRate asks for a fresh matrix at the next iteration.
    double test = result.increment_norm;
    if (modified) {
      if (k > 1 && previous_norm > 0.0) ws.rate = result.increment_norm / previous_norm;
      if (ws.rate >= 1.0) {
        test = std::numeric_limits<double>::infinity();
      } else if (ws.rate > 0.0) {
        test *= std::max(1.0, ws.rate / (1.0 - ws.rate));
      }
      if (ws.rate > kRefreshRate) ws.matrix_valid = false;
      previous_norm = result.increment_norm;
    }
    if (test <= 1.0) break;
    if (k == settings.max_iterations) {
      result.failure = StepFailure::kNoConvergence;
      return result;
    }
  }

  // Converged: residual and force history at the new state, algorithmic acceleration a_{n+1}.
  if (!CalcResidual(c, at, ws, stats)) {
    result.failure = StepFailure::kForces;
    return result;
  }
  result.residual_norm = ws.r.cwiseAbs().maxCoeff();
  if (!std::isfinite(result.residual_norm) || !ws.q.allFinite() || !ws.v.allFinite() || !ws.lambda.allFinite()) {
    result.failure = StepFailure::kNonFinite;
    return result;
  }
  ws.eom.CalcForceResidual(ws.lambda, ws.history);
  ws.a = ((1.0 - c.alpha_f) * ws.qdd + c.alpha_f * ws.qdd_n - c.alpha_m * ws.a_n) / (1.0 - c.alpha_m);
  return result;
}

// How a step or the run failed: status, the reason in words and the short flag.
struct Failure {
  SolveReport::Status status;
  std::string message;
  std::string flag;
};

// The failure of a step.
Failure DescribeFailure(AlphaScheme scheme, const StepResult& step, double t_new, double h, int halvings) {
  // Where: " at t = ... s (step ... s[ after N halvings])", without round-off digits.
  std::string where(" at t = ");
  where += FormatRounded(t_new, 12);
  where += " s (step ";
  where += FormatRounded(h, 6);
  where += " s";
  if (halvings > 0) {
    where += " after ";
    where += std::to_string(halvings);
    where += " halvings";
  }
  where += ")";
  std::string iteration(" in Newton iteration ");
  iteration += std::to_string(step.iterations);
  std::string message(ToString(scheme));
  // Why, with the norms that tell how far off the iteration was.
  switch (step.failure) {
    case StepFailure::kForces:
      message += " step failed" + where + ": the forces could not be evaluated (non-finite value or inverted " +
                 "element frame)" + iteration;
      return {SolveReport::Status::kEvaluationFailed, message, "FORCE_FAIL"};
    case StepFailure::kNonFinite:
      message += " step failed" + where + ": non-finite residual or increment" + iteration + " (max residual " +
                 FormatRounded(step.residual_norm) + ")";
      return {SolveReport::Status::kEvaluationFailed, message, "NON_FINITE"};
    case StepFailure::kSingular:
      message += " step failed" + where + ": singular iteration matrix" + iteration;
      return {SolveReport::Status::kSingular, message, "SINGULAR"};
    case StepFailure::kNoConvergence:
    case StepFailure::kNone: break;
  }
  message += " Newton iteration did not converge" + where + ": WRMS increment " + FormatRounded(step.increment_norm) +
             " after " + std::to_string(step.iterations) + " iterations (max residual " +
             FormatRounded(step.residual_norm) + ")";
  return {SolveReport::Status::kNoConvergence, message, "NEWTON_FAIL"};
}

// Ends the run: failed report with status, message and flag, time reached.
void Fail(Trajectory& trajectory, double t_reached, Failure failure) {
  trajectory.report.status = failure.status;
  trajectory.report.message = std::move(failure.message);
  trajectory.report.flag = std::move(failure.flag);
  trajectory.t_reached = t_reached;
  trajectory.report.iterations = trajectory.stats.newton_iterations;
}

}  // namespace

void Validate(const GeneralizedAlphaSettings& s) {
  RequireLabelled(s.dt > 0.0, "time step", "dt", s.dt, "s", "finite and > 0");
  RequireLabelled(s.rho_inf >= 0.0 && s.rho_inf <= 1.0, "spectral radius", "rho_inf", s.rho_inf, "", "in [0, 1]");
  RequireLabelled(s.alpha >= -1.0 / 3.0 && s.alpha <= 0.0, "HHT", "alpha", s.alpha, "", "in [-1/3, 0]");
  // Newmark's parameters in the range of every published choice (beta up to (gamma + 1/2)^2 / 4
  // <= 0.5625 with gamma <= 1): far beyond it the scheme only damps the motion into standstill.
  RequireLabelled(s.beta > 0.0 && s.beta <= 1.0, "Newmark", "beta", s.beta, "", "in (0, 1]");
  RequireLabelled(s.gamma >= 0.5 && s.gamma <= 1.0, "Newmark", "gamma", s.gamma, "", "in [1/2, 1]");
  RequireLabelled(s.rtol > 0.0 && s.rtol < 1.0, "Newton tolerance", "rtol", s.rtol, "", "in (0, 1)");
  RequireCount(s.max_iterations >= 1, "max_iterations", s.max_iterations, ">= 1");
  RequireCount(s.max_halvings >= 0, "max_halvings", s.max_halvings, ">= 0");
}

Trajectory IntegrateGeneralizedAlpha(const Assembly& assembly, const DynamicSettings& dyn,
                                     const GeneralizedAlphaSettings& settings, const SampleCallback& on_sample) {
  const int n = assembly.num_q();
  Validate(dyn, n);
  Validate(settings);
  const Model& model = assembly.model();
  const Coefficients c = MakeCoefficients(settings);
  const Deadline deadline(dyn.max_seconds, dyn.started);

  // The start: a consistent initial state at t0 (a_0 = qdd_0), or the state a run stopped at.
  const RunState* resume = dyn.resume;
  if (resume) RequireResumable(*resume, dyn, n, assembly.num_lambda());
  if (resume && !(resume->h_run > 0.0)) throw std::invalid_argument("resume: the state has no step size");
  StartCorrection correction;
  State initial;
  if (!resume) {
    const Eigen::VectorXd q_start = dyn.q0.size() != 0 ? dyn.q0 : model.reference();
    const Eigen::VectorXd v_start = dyn.v0.size() != 0 ? dyn.v0 : Eigen::VectorXd::Zero(n);
    InitialConditionSettings start_settings;
    start_settings.assemble = dyn.assemble;
    initial = ConsistentState(assembly, dyn.t0, q_start, v_start, start_settings, &correction);
  }

  // Workspace, tolerances and the start values of the history.
  Workspace ws(assembly);
  const ReferenceScales scales = Scales(assembly, Instant{dyn.t0, 1.0});
  for (int i = 0; i < n; ++i) ws.atol_q(i) = IsSlope(i) ? settings.rtol : settings.rtol * scales.length;
  ws.atol_lambda.setConstant(settings.rtol * scales.force);
  ws.q_n = resume ? resume->q : initial.q;
  ws.v_n = resume ? resume->v : initial.v;
  ws.qdd_n = resume ? resume->qdd : initial.a;
  ws.a_n = resume ? resume->a : initial.a;
  ws.lambda_n = resume ? resume->lambda : initial.lambda;
  Trajectory trajectory;
  trajectory.start = resume ? resume->start : correction;
  if (resume) {
    trajectory.stats = resume->stats;
    trajectory.sample_count = resume->sample_count;
  }
  trajectory.stats.last_order = 2;
  const double t_start = resume ? resume->t : dyn.t0;
  trajectory.t_reached = t_start;
  const OutputTimes output_times(dyn);
  if (dyn.keep_samples) trajectory.samples.reserve(static_cast<std::size_t>(output_times.size()) + 1);
  const auto emit = [&](double t) {
    trajectory.Add(MakeSample(assembly, t, ws.q_n, ws.v_n, ws.lambda_n), dyn.keep_samples, on_sample);
  };
  // Nominal step [s] (dt unless reduced by halvings), its lower bound and the count of
  // consecutive successful steps since the last change.
  double h_run = resume ? resume->h_run : settings.dt;
  const double h_min = std::ldexp(settings.dt, -settings.max_halvings);
  int successes = resume ? resume->successes : 0;
  double t = t_start;
  long k = resume ? resume->next_output : 0;  // the output time being stepped to
  IntegratorStats& stats = trajectory.stats;
  // The state at the current step boundary, for a checkpoint and the trajectory's end.
  const auto state = [&]() {
    RunState r;
    r.t = t;
    r.next_output = k;
    r.sample_count = trajectory.sample_count;
    r.q = ws.q_n;
    r.v = ws.v_n;
    r.lambda = ws.lambda_n;
    r.qdd = ws.qdd_n;
    r.a = ws.a_n;
    r.h_run = h_run;
    r.successes = successes;
    r.stats = stats;
    r.start = trajectory.start;
    return r;
  };
  CheckpointTimer checkpoints(dyn);
  // The first sample, before anything can fail (not again when resuming).
  if (!resume) emit(dyn.t0);
  if (!ws.eom.Evaluate(Instant{t_start, 1.0}, ws.q_n, ws.v_n)) {
    Fail(trajectory, t_start,
         {SolveReport::Status::kEvaluationFailed,
          "the forces at t = " + FormatNumber(t_start) +
              " s could not be evaluated (non-finite value or inverted element frame)",
          "FORCE_FAIL"});
    trajectory.end = state();
    return trajectory;
  }
  ws.eom.CalcForceResidual(ws.lambda_n, ws.history_n);

  // Time loop: steps of dt, shortened to land on every output time.
  double last_residual = 0.0;
  for (; k < output_times.size(); ++k) {
    const double t_out = output_times[k];
    while (t < t_out) {
      checkpoints.Offer(state);
      // The stop request, the wall-time and step-count bounds.
      if (const StopCause cause = deadline.Check(); cause != StopCause::kNone) {
        const SolveReport stopped = StoppedReport(
            deadline, cause, "", " at t = " + FormatNumber(t) + " s after " + std::to_string(stats.steps) + " steps");
        Fail(trajectory, t, {stopped.status, stopped.message, stopped.flag});
        trajectory.end = state();
        return trajectory;
      }
      if (stats.steps >= dyn.max_steps) {
        Fail(trajectory, t,
             {SolveReport::Status::kStepLimit,
              "step limit max_steps = " + std::to_string(dyn.max_steps) + " reached at t = " + FormatNumber(t) + " s",
              "MAX_STEPS"});
        trajectory.end = state();
        return trajectory;
      }
      // Step size: the nominal h_run, or exactly the time left when it is within the landing
      // tolerance.
      const double left = t_out - t;
      double h = left <= (1.0 + kLandingFraction) * h_run ? left : h_run;
      // Attempts: the step, then optionally its halvings down to h_min.
      int halvings = 0;
      double t_new = 0.0;
      for (;;) {
        t_new = h == left ? t_out : t + h;
        StepResult step = TryStep(c, settings, t_new, h, ws, stats);
        if (step.failure != StepFailure::kNone && step.kept_matrix) {
          // The kept matrix failed: once more with Newton's method (counted as a convergence
          // failure, as IDA counts its failures with an old Jacobian).
          ++stats.convergence_failures;
          ws.matrix_valid = false;
          step = TryStep(c, settings, t_new, h, ws, stats, true);
        }
        if (step.failure == StepFailure::kNone) {
          last_residual = step.residual_norm;
          if (dyn.log) {
            dyn.log("t = " + FormatRounded(t_new, 12) + " s: step " + FormatRounded(h, 6) + " s, " +
                    std::to_string(step.iterations) + " Newton iterations, max residual " +
                    FormatRounded(step.residual_norm));
          }
          break;
        }
        ++stats.convergence_failures;
        if (dyn.log) {
          dyn.log("t = " + FormatNumber(t_new) + " s: step " + FormatNumber(h) +
                  " s failed: " + DescribeFailure(settings.scheme, step, t_new, h, halvings).message);
        }
        // Halve while h/2 >= h_min (relative slack kLandingFraction: a landing step carries the
        // round-off of t).
        if (settings.halve_on_failure && 0.5 * h >= (1.0 - kLandingFraction) * h_min) {
          h *= 0.5;
          ++halvings;
          continue;
        }
        Fail(trajectory, t, DescribeFailure(settings.scheme, step, t_new, h, halvings));
        trajectory.report.residual_norm = step.residual_norm;
        trajectory.end = state();
        return trajectory;
      }
      // Nominal step after halvings: keep the step that worked, double it again after
      // kStepsBeforeDoubling consecutive successful steps (at most up to dt).
      if (halvings > 0) {
        h_run = h;
        successes = 0;
      } else if (h_run < settings.dt && ++successes >= kStepsBeforeDoubling) {
        h_run = std::min(2.0 * h_run, settings.dt);
        successes = 0;
      }
      // Accept: the iterate becomes the state at t_n.
      ws.q_n.swap(ws.q);
      ws.v_n.swap(ws.v);
      ws.qdd_n.swap(ws.qdd);
      ws.a_n.swap(ws.a);
      ws.lambda_n.swap(ws.lambda);
      ws.history_n.swap(ws.history);
      t = t_new;
      trajectory.t_reached = t;
      ++stats.steps;
      stats.last_step = h;
    }
    // The sample at the output time.
    emit(t_out);
  }

  // Success report.
  trajectory.end = state();
  trajectory.report.status = SolveReport::Status::kSuccess;
  trajectory.report.flag = "SUCCESS";
  trajectory.report.iterations = stats.newton_iterations;
  trajectory.report.residual_norm = last_residual;
  trajectory.report.message = std::string(ToString(settings.scheme)) + ": reached t = " + FormatNumber(t) + " s in " +
                              std::to_string(stats.steps) + " steps, " + std::to_string(stats.newton_iterations) +
                              " Newton iterations, " + std::to_string(stats.convergence_failures) +
                              " convergence failures";
  return trajectory;
}

}  // namespace ancf
