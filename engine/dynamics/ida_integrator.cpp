// IDA adapter (see ida_integrator.hpp).
#include "engine/dynamics/ida_integrator.hpp"
#include "engine/base/errors.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <ida/ida.h>
#include <ida/ida_ls.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "engine/assembly/scales.hpp"
#include "engine/base/format.hpp"
#include "engine/dynamics/ggl_residual.hpp"
#include "engine/dynamics/initial_conditions.hpp"
#include "engine/model/dofs.hpp"
#include "engine/sundials/sundials.hpp"

namespace ancf {
namespace {

struct IdaDeleter {
  void operator()(void* mem) const { IDAFree(&mem); }
};

// What the IDA callbacks read and write.
struct IdaProblem {
  GglSystem ggl;
  std::vector<double> values;  // Jacobian values in ggl.pattern() order
  bool dense = false;
  std::string last_error;
  // The wall-time bound and the stop request: the residual callback ends the run (returns -1)
  // once one has come, and records why.
  Deadline deadline;
  StopCause stopped = StopCause::kNone;

  IdaProblem(const Assembly& a, const Deadline& d)
      : ggl(a), values(static_cast<std::size_t>(ggl.pattern().nnz())), deadline(d) {}
};

// The callbacks never throw (docs/reliability.md, section 5): anything unexpected is fatal (-1) for IDA.
int ResidualCallback(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* data) {
  try {
    auto* p = static_cast<IdaProblem*>(data);
    if (const StopCause cause = p->deadline.Check(); cause != StopCause::kNone) {
      p->stopped = cause;
      return -1;
    }
    return p->ggl.Residual(t, sundials::AsEigen(y), sundials::AsEigen(yp), sundials::AsEigen(r)) ? 0 : 1;
  } catch (...) {
    return -1;
  }
}

int JacobianCallback(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector, N_Vector, SUNMatrix J, void* data, N_Vector,
                     N_Vector, N_Vector) try {
  auto* p = static_cast<IdaProblem*>(data);
  const bool ok = p->ggl.Jacobian(t, cj, sundials::AsEigen(y), p->values);
  const CscPattern& pattern = p->ggl.pattern();
  if (p->dense) {
    // Dense: J was zeroed by IDA; copy the CSC entries.
    for (Index c = 0; c < pattern.cols; ++c) {
      for (Index k = pattern.colptr[c]; k < pattern.colptr[c + 1]; ++k)
        SM_ELEMENT_D(J, pattern.rowind[k], c) = p->values[k];
    }
  }
  // Sparse: J's values are p->values, assigned by the GGL Jacobian.
  return ok ? 0 : 1;
} catch (...) {
  return -1;
}

void ErrorHandler(int, const char* module, const char* function, char* msg, void* data) noexcept {
  try {
    static_cast<IdaProblem*>(data)->last_error =
        std::string(module ? module : "") + ":" + (function ? function : "") + ": " + (msg ? msg : "");
  } catch (...) {
  }
}

std::string FlagName(int flag) {
  std::unique_ptr<char, decltype(&std::free)> name(IDAGetReturnFlagName(flag), &std::free);
  return name ? std::string(name.get()) : std::to_string(flag);
}

// The reason of a failed IDASolve in words (what our callbacks and settings make it mean).
std::string Describe(int flag) {
  switch (flag) {
    case IDA_ERR_FAIL: return "the local error test failed repeatedly (or with the minimum step)";
    case IDA_CONV_FAIL: return "the Newton iteration failed to converge repeatedly (or with the minimum step)";
    case IDA_TOO_MUCH_ACC: return "the requested accuracy is below what the arithmetic can deliver";
    case IDA_LSETUP_FAIL:
    case IDA_LSOLVE_FAIL:
      return "the linear solver failed (singular iteration matrix: redundant constraints or a degenerate element)";
    case IDA_REP_RES_ERR:
    case IDA_FIRST_RES_FAIL:
      return "the forces could not be evaluated (non-finite value or inverted element, det F <= 0)";
    case IDA_RES_FAIL: return "the residual failed unrecoverably";
    default: return "IDA could not continue";
  }
}

// The engine's status of a failed IDASolve.
SolveReport::Status StatusOf(int flag) {
  switch (flag) {
    case IDA_LSETUP_FAIL:
    case IDA_LSOLVE_FAIL: return SolveReport::Status::kSingular;
    case IDA_REP_RES_ERR:
    case IDA_FIRST_RES_FAIL:
    case IDA_RES_FAIL: return SolveReport::Status::kEvaluationFailed;
    default: return SolveReport::Status::kNoConvergence;
  }
}

void Check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string(call) + " failed: " + FlagName(flag));
}

// The linear-solver interface functions return IDALS_* codes.
void CheckLs(int flag, const char* call) {
  if (flag < 0) {
    std::unique_ptr<char, decltype(&std::free)> name(IDAGetLinReturnFlagName(flag), &std::free);
    throw std::runtime_error(std::string(call) + " failed: " + (name ? name.get() : std::to_string(flag)));
  }
}

double ValueOr(double value, double fallback) { return std::isfinite(value) ? value : fallback; }

}  // namespace

void Validate(const IdaSettings& s) {
  RequireParameter(s.rtol > 0.0 && s.rtol < 1.0, "rtol", s.rtol, "", "in (0, 1)");
  // Absolute tolerances: NaN means derived.
  const std::pair<const char*, double> atols[] = {{"atol_position", s.atol_position},
                                                  {"atol_slope", s.atol_slope},
                                                  {"atol_velocity", s.atol_velocity},
                                                  {"atol_multiplier", s.atol_multiplier},
                                                  {"atol", s.atol}};
  for (const auto& [key, atol] : atols) {
    if (!std::isnan(atol)) RequireParameter(atol > 0.0, key, atol, "", "> 0");
  }
  RequireParameter(s.max_step >= 0.0, "max_step", s.max_step, "s", ">= 0 (0 = no limit)");
  RequireParameter(s.min_step >= 0.0 && !(s.max_step > 0.0 && s.min_step > s.max_step), "min_step", s.min_step, "s",
                   ">= 0 (0 = none) and not above max_step");
  RequireCount(s.max_order >= 1 && s.max_order <= 5, "max_order", s.max_order, "in [1, 5]");
  RequireCount(s.max_iterations >= 1, "max_iterations", s.max_iterations, ">= 1");
  RequireParameter(s.delta_cj >= 0.0 && s.delta_cj < 1.0, "delta_cj", s.delta_cj, "", "in [0, 1)");
  RequireCount(s.dense_threshold >= 0, "dense_threshold", s.dense_threshold, ">= 0");
}

Trajectory IntegrateIda(const Assembly& assembly, const DynamicSettings& dyn, const IdaSettings& settings,
                        const SampleCallback& on_sample) {
  Validate(settings);
  const Model& model = assembly.model();
  const int n = assembly.num_q(), m = assembly.num_lambda();
  Validate(dyn, n);
  const Deadline deadline(dyn.max_seconds, dyn.started);
  // The GGL system has 2 (n + m) unknowns; a dense Jacobian of them must fit (checked first).
  const bool dense =
      settings.linear_solver == IdaSettings::LinearSolver::kDense ||
      (settings.linear_solver == IdaSettings::LinearSolver::kAuto && 2 * (n + m) <= settings.dense_threshold);
  if (dense) {
    RequireDenseFits("linear_solver", 2 * (n + m), 1, "the GGL Jacobian",
                     "klu (--linear-solver klu; linear_solver: \"klu\" in a model file)");
  }

  // Consistent initial values: y = [q, v, lambda, mu = 0], y' = [v, a, 0, 0], at t0 or at the
  // state a run stopped at (IDA's history begins anew there; a and lambda are recomputed).
  const RunState* resume = dyn.resume;
  if (resume) RequireResumable(*resume, dyn, n, m);
  const double t_start = resume ? resume->t : dyn.t0;
  const Eigen::VectorXd q0 = resume ? resume->q : dyn.q0.size() ? dyn.q0 : model.reference();
  const Eigen::VectorXd v0 = resume ? resume->v : dyn.v0.size() ? dyn.v0 : Eigen::VectorXd::Zero(n);
  InitialConditionSettings start_settings;
  start_settings.assemble = dyn.assemble && !resume;
  StartCorrection correction;
  const State s0 = ConsistentState(assembly, t_start, q0, v0, start_settings, &correction);
  if (resume) correction = resume->start;
  const IntegratorStats base = resume ? resume->stats : IntegratorStats{};

  IdaProblem problem(assembly, deadline);
  const int N = problem.ggl.size();
  problem.dense = dense;

  sundials::Context ctx;
  sundials::Vector y = sundials::MakeVector(N, ctx), yp = sundials::MakeVector(N, ctx);
  sundials::Vector id = sundials::MakeVector(N, ctx), atol = sundials::MakeVector(N, ctx);
  {
    auto ye = sundials::AsEigen(y.get()), ype = sundials::AsEigen(yp.get());
    ye.segment(0, n) = s0.q;
    ye.segment(n, n) = s0.v;
    ye.segment(2 * n, m) = s0.lambda;
    ype.segment(0, n) = s0.v;
    ype.segment(n, n) = s0.a;
  }
  // Reference scales and the absolute tolerances per variable class.
  const ReferenceScales scales = Scales(assembly, Instant{dyn.t0, 1.0});
  const double L_ref = scales.length, V_ref = scales.velocity, F_ref = scales.force;
  const double rtol = settings.rtol;
  const double a_pos = ValueOr(settings.atol, ValueOr(settings.atol_position, rtol * L_ref));
  const double a_slope = ValueOr(settings.atol, ValueOr(settings.atol_slope, rtol));
  const double a_vel = ValueOr(settings.atol, ValueOr(settings.atol_velocity, rtol * V_ref));
  const double a_rate = ValueOr(settings.atol, ValueOr(settings.atol_velocity, rtol * V_ref) / L_ref);
  const double a_lambda = ValueOr(settings.atol, ValueOr(settings.atol_multiplier, rtol * F_ref));
  {
    auto ide = sundials::AsEigen(id.get()), at = sundials::AsEigen(atol.get());
    ide.head(2 * n).setOnes();
    ide.tail(2 * m).setZero();
    // Beam slope rates out of the error test unless asked for (see
    // IdaSettings::slope_rate_error_test); a rigid body's axis rates, its angular velocity,
    // always in.
    if (!settings.slope_rate_error_test) {
      std::vector<bool> rigid(static_cast<std::size_t>(model.num_nodes()), false);
      for (const RigidBody& body : model.rigid_bodies()) rigid[static_cast<std::size_t>(body.node)] = true;
      for (int i = 0; i < n; ++i) {
        if (IsSlope(i) && !rigid[static_cast<std::size_t>(i / kNodeDofs)]) ide(n + i) = 0.0;
      }
    }
    for (int i = 0; i < n; ++i) {
      const bool position = !IsSlope(i);
      at(i) = position ? a_pos : a_slope;
      at(n + i) = position ? a_vel : a_rate;
    }
    at.segment(2 * n, m).setConstant(a_lambda);
    at.segment(2 * n + m, m).setConstant(ValueOr(settings.atol, a_pos));
  }

  // IDA and its linear solver.
  std::unique_ptr<void, IdaDeleter> ida(IDACreate(ctx));
  if (!ida) throw std::runtime_error("IDACreate failed");
  Check(IDASetErrHandlerFn(ida.get(), ErrorHandler, &problem), "IDASetErrHandlerFn");
  Check(IDAInit(ida.get(), ResidualCallback, t_start, y.get(), yp.get()), "IDAInit");
  Check(IDASVtolerances(ida.get(), rtol, atol.get()), "IDASVtolerances");
  Check(IDASetUserData(ida.get(), &problem), "IDASetUserData");
  Check(IDASetId(ida.get(), id.get()), "IDASetId");
  Check(IDASetSuppressAlg(ida.get(), SUNTRUE), "IDASetSuppressAlg");
  Check(IDASetMaxOrd(ida.get(), settings.max_order), "IDASetMaxOrd");
  Check(IDASetMaxNonlinIters(ida.get(), settings.max_iterations), "IDASetMaxNonlinIters");
  if (settings.max_step > 0.0) Check(IDASetMaxStep(ida.get(), settings.max_step), "IDASetMaxStep");
  if (settings.min_step > 0.0) Check(IDASetMinStep(ida.get(), settings.min_step), "IDASetMinStep");
  Check(IDASetStopTime(ida.get(), dyn.t_end), "IDASetStopTime");
  Check(IDASetDeltaCjLSetup(ida.get(), settings.delta_cj), "IDASetDeltaCjLSetup");
  // The first step: IDA's own guess 0.5 / ||y'|| makes the first-order change one error weight,
  // which for a body that starts moving fast (a spinning rigid body: ||y'|| ~ w / rtol) is orders
  // of magnitude below the step the error test accepts; there the index-2 multipliers are
  // ill-conditioned (their Newton corrections grow like cj = 1/h times the round-off of the
  // velocity constraint) and the corrector fails. The step whose second-order term
  // h^2 ||q''|| / 2 is one weight (the local error of the first BDF step) is used instead,
  // at most 1e-3 of the run and max_step.
  {
    const auto at = sundials::AsEigen(atol.get());
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double weighted = s0.a(i) / (rtol * std::abs(s0.q(i)) + at(i));
      sum += weighted * weighted;
    }
    const double a_norm = std::sqrt(sum / n);
    double h0 = 1e-3 * (dyn.t_end - dyn.t0);
    if (a_norm > 0.0) h0 = std::min(h0, std::sqrt(2.0 / a_norm));
    if (settings.max_step > 0.0) h0 = std::min(h0, settings.max_step);
    Check(IDASetInitStep(ida.get(), h0), "IDASetInitStep");
  }
  sundials::Matrix J;
  sundials::LinearSolver ls;
  if (problem.dense) {
    J.reset(SUNDenseMatrix(N, N, ctx));
    if (!J) throw std::runtime_error("SUNDenseMatrix failed");
    ls.reset(SUNLinSol_Dense(y.get(), J.get(), ctx));
    if (!ls) throw std::runtime_error("SUNLinSol_Dense failed");
  } else {
    J = sundials::MakeValuesMatrix(problem.values, false, ctx);
    ls = sundials::MakeKlu(problem.ggl.pattern(), ctx);
  }
  CheckLs(IDASetLinearSolver(ida.get(), ls.get(), J.get()), "IDASetLinearSolver");
  CheckLs(IDASetJacFn(ida.get(), JacobianCallback), "IDASetJacFn");

  Trajectory traj;
  traj.start = correction;
  sundials::Vector y_interp = sundials::MakeVector(N, ctx);
  auto emit = [&](double t, N_Vector state) {
    const auto ye = sundials::AsEigen(state);
    traj.Add(MakeSample(assembly, t, ye.segment(0, n), ye.segment(n, n), ye.segment(2 * n, m)), dyn.keep_samples,
             on_sample);
    traj.t_reached = t;
  };
  // The statistics so far (this run's IDA counters on top of the resumed run's) and the state at
  // the last output time produced, where a resumed run would start.
  const auto stats_now = [&]() {
    IntegratorStats st = base;
    long v = 0;
    Check(IDAGetNumSteps(ida.get(), &v), "IDAGetNumSteps");
    st.steps += v;
    Check(IDAGetNumResEvals(ida.get(), &v), "IDAGetNumResEvals");
    st.residual_evaluations += v;
    CheckLs(IDAGetNumJacEvals(ida.get(), &v), "IDAGetNumJacEvals");
    st.jacobian_evaluations += v;
    Check(IDAGetNumNonlinSolvIters(ida.get(), &v), "IDAGetNumNonlinSolvIters");
    st.newton_iterations += v;
    Check(IDAGetNumErrTestFails(ida.get(), &v), "IDAGetNumErrTestFails");
    st.error_test_failures += v;
    Check(IDAGetNumNonlinSolvConvFails(ida.get(), &v), "IDAGetNumNonlinSolvConvFails");
    st.convergence_failures += v;
    return st;
  };
  RunState last_output;
  const auto keep_output = [&](double t_out, long next_output, N_Vector state, N_Vector rate) {
    const auto ye = sundials::AsEigen(state), ype = sundials::AsEigen(rate);
    last_output.t = t_out;
    last_output.next_output = next_output;
    last_output.sample_count = traj.sample_count;
    last_output.q = ye.segment(0, n);
    last_output.v = ye.segment(n, n);
    last_output.lambda = ye.segment(2 * n, m);
    last_output.qdd = ype.segment(n, n);
    last_output.a = last_output.qdd;
    last_output.stats = stats_now();
    last_output.start = correction;
  };
  if (resume) {
    traj.sample_count = resume->sample_count;
    traj.t_reached = t_start;
  } else {
    emit(dyn.t0, y.get());
  }
  keep_output(t_start, resume ? resume->next_output : 0, y.get(), yp.get());
  sundials::Vector yp_interp = sundials::MakeVector(N, ctx);
  CheckpointTimer checkpoints(dyn);

  // Output loop. IDA_NORMAL interpolates to each output time. With output_every_step IDA takes
  // one internal step per call; the output times it passed are interpolated (IDAGetDky into a
  // separate vector), then the step itself is sampled. Before each call IDA's step limit is set
  // to what is left of dyn.max_steps, so the bound holds over the whole run.
  const OutputTimes outputs(dyn);
  long next = resume ? resume->next_output : 0;
  int flag = IDA_SUCCESS;
  double t = t_start;
  long steps = 0;
  // A resumed run whose step budget is used up stops before IDA starts (0 or less would mean
  // IDA's default of 500 or none).
  if (base.steps >= dyn.max_steps) flag = IDA_TOO_MUCH_WORK;
  while (flag >= 0 && next < outputs.size()) {
    Check(IDASetMaxNumSteps(ida.get(), std::max(1L, dyn.max_steps - base.steps - steps)), "IDASetMaxNumSteps");
    if (!settings.output_every_step) {
      flag = IDASolve(ida.get(), outputs[next], &t, y.get(), yp.get(), IDA_NORMAL);
      if (flag < 0) break;
      emit(outputs[next], y.get());
      ++next;
      keep_output(outputs[next - 1], next, y.get(), yp.get());
    } else {
      flag = IDASolve(ida.get(), dyn.t_end, &t, y.get(), yp.get(), IDA_ONE_STEP);
      if (flag < 0) break;
      while (next < outputs.size() && outputs[next] <= t) {
        Check(IDAGetDky(ida.get(), outputs[next], 0, y_interp.get()), "IDAGetDky");
        Check(IDAGetDky(ida.get(), outputs[next], 1, yp_interp.get()), "IDAGetDky");
        emit(outputs[next], y_interp.get());
        ++next;
        keep_output(outputs[next - 1], next, y_interp.get(), yp_interp.get());
      }
      if (t > traj.t_reached) emit(t, y.get());
    }
    Check(IDAGetNumSteps(ida.get(), &steps), "IDAGetNumSteps");
    if (dyn.log) {
      long iterations = 0;
      int order = 0;
      double h = 0.0;
      Check(IDAGetNumNonlinSolvIters(ida.get(), &iterations), "IDAGetNumNonlinSolvIters");
      Check(IDAGetLastOrder(ida.get(), &order), "IDAGetLastOrder");
      Check(IDAGetLastStep(ida.get(), &h), "IDAGetLastStep");
      dyn.log("t = " + FormatRounded(t, 12) + " s: " + std::to_string(steps) + " steps, order " +
              std::to_string(order) + ", last step " + FormatRounded(h) + " s, " + std::to_string(iterations) +
              " Newton iterations so far");
    }
    if (next == outputs.size()) break;
    checkpoints.Offer([&] { return last_output; });
    // Both bounds between calls too: the budget may be used up exactly, the clock may have run
    // out after the last residual.
    if (base.steps + steps >= dyn.max_steps) {
      flag = IDA_TOO_MUCH_WORK;
      break;
    }
    if (const StopCause cause = deadline.Check(); cause != StopCause::kNone) {
      problem.stopped = cause;
      break;
    }
  }

  // Statistics, over the resumed run too.
  traj.stats = stats_now();
  const long nst = traj.stats.steps, nni = traj.stats.newton_iterations;
  Check(IDAGetLastStep(ida.get(), &traj.stats.last_step), "IDAGetLastStep");
  Check(IDAGetLastOrder(ida.get(), &traj.stats.last_order), "IDAGetLastOrder");
  traj.report.iterations = nni;
  traj.end = last_output;
  double t_fail = t;
  IDAGetCurrentTime(ida.get(), &t_fail);
  const std::string where =
      " at t = " + FormatNumber(t_fail) + " s (last output t = " + FormatNumber(traj.t_reached) + " s)";
  if (problem.stopped != StopCause::kNone) {
    traj.report = StoppedReport(deadline, problem.stopped, "IDA stopped" + where + ": ",
                                " after " + std::to_string(nst) + " steps");
    traj.report.iterations = nni;
  } else if (flag == IDA_TOO_MUCH_WORK) {
    traj.report.status = SolveReport::Status::kStepLimit;
    traj.report.flag = FlagName(flag);
    traj.report.message = "IDA failed" + where + " (" + traj.report.flag +
                          "): step limit max_steps = " + std::to_string(dyn.max_steps) + " reached before t_end";
  } else if (flag < 0) {
    traj.report.status = StatusOf(flag);
    traj.report.flag = FlagName(flag);
    traj.report.message = "IDA failed" + where + " (" + traj.report.flag + "): " + Describe(flag) +
                          (problem.last_error.empty() ? "" : "; " + problem.last_error);
  } else {
    traj.report.status = SolveReport::Status::kSuccess;
    traj.report.flag = FlagName(flag);
    traj.report.message = "reached t = " + FormatNumber(traj.t_reached) + " s in " + std::to_string(nst) + " steps";
  }
  return traj;
}

}  // namespace ancf
