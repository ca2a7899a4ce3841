// KINSOL + KLU statics with load stepping and bisection (see statics.hpp; docs/theory.md §9).
#include "engine/statics/statics.hpp"
#include "engine/base/errors.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/LU>
#include <kinsol/kinsol.h>
#include <kinsol/kinsol_ls.h>

#include "engine/assembly/constraint_rank.hpp"
#include "engine/assembly/equation_of_motion.hpp"
#include "engine/assembly/scales.hpp"
#include "engine/base/format.hpp"
#include "engine/linalg/kkt_system.hpp"
#include "engine/model/dofs.hpp"
#include "engine/sundials/sundials.hpp"

namespace ancf {
namespace {

// Smallest reference force, as a fraction of the largest axial stiffness E A of the elements.
// The internal forces carry a round-off floor of a few eps E A (the strain E = (F^T F - C0)/2 is
// computed from terms of order one), so tolerance * F_ref must stay well above it: with 1e-4
// and the default tolerance 1e-10 the residual bound is 1e-14 E A, about 100 eps E A [-].
constexpr double kMinReferenceForce = 1e-4;
// KINSOL's scaled step tolerance: a Newton step below it (positions relative to L_ref, slopes
// absolute, multipliers relative to F_ref) ends the iteration with KIN_STEP_LT_STPTOL.
constexpr double kScaledStepTolerance = 1e-12;
// Such a stalled iteration is accepted as converged when the scaled residual is within this
// factor of the tolerance: the increments are at round-off level while the residual sits on the
// round-off floor of the large internal forces of the stiff slope rows.
constexpr double kStallFactor = 1e3;

struct KinsolDeleter {
  void operator()(void* mem) const { KINFree(&mem); }
};

// Everything the KINSOL callbacks read and write, sized once: the equation of motion with a = 0
// (wM = 0), its KKT layout in KINSOL's matrix, the iterate.
struct StaticProblem {
  EquationOfMotion eom;
  KktSystem kkt;
  Instant at;
  int n, m;
  Eigen::VectorXd q, lambda, v0;
  std::string last_error;

  StaticProblem(const Assembly& a, double time)
      : eom(a),
        kkt(a.qq_pattern(), a.g_pattern()),
        at{time, 0.0},
        n(a.num_q()),
        m(a.num_lambda()),
        q(n),
        lambda(m),
        v0(Eigen::VectorXd::Zero(n)) {}

  void Unpack(N_Vector u) {
    const auto x = sundials::AsEigen(u);
    q = x.head(n);
    lambda = x.tail(m);
  }

  // R = [-Q(q) + Phi_q^T lambda; Phi(q)]; false on a non-finite value or inverted frame.
  bool Residual(Eigen::Ref<Eigen::VectorXd> r) {
    const bool ok = eom.Evaluate(at, q, v0);
    eom.CalcForceResidual(lambda, r.head(n));
    if (m > 0) eom.assembly().CalcPhi(at, q, r.tail(m));
    return ok && r.allFinite();
  }
};

// The callbacks never throw (docs/reliability.md, section 5): anything unexpected is fatal (-1) for KINSOL.
int ResidualCallback(N_Vector u, N_Vector fval, void* data) {
  try {
    auto* p = static_cast<StaticProblem*>(data);
    p->Unpack(u);
    return p->Residual(sundials::AsEigen(fval)) ? 0 : 1;
  } catch (...) {
    return -1;
  }
}

int JacobianCallback(N_Vector u, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector) try {
  auto* p = static_cast<StaticProblem*>(data);
  p->Unpack(u);
  // Into the values KINSOL zeroed: [K + (G^T lambda)_q, G^T; G, 0] with the tangent added
  // straight into its block and G that of the residual KINSOL evaluated at this iterate.
  const std::span<double> values = sundials::Values(J);
  const bool ok = p->eom.AddTangent(p->at, p->q, p->v0, p->lambda, 1.0, 0.0, 0.0, p->kkt.H(values));
  p->eom.EvaluateConstraintJacobian(p->at, p->q);
  p->kkt.AddConstraintJacobian(p->eom.constraint_jacobian(), values);
  return ok ? 0 : 1;
} catch (...) {
  return -1;
}

void ErrorHandler(int, const char* module, const char* function, char* msg, void* data) noexcept {
  try {
    static_cast<StaticProblem*>(data)->last_error =
        std::string(module ? module : "") + ":" + (function ? function : "") + ": " + (msg ? msg : "");
  } catch (...) {
  }
}

// What a failed KINSol means here, in words.
std::string Describe(int flag) {
  switch (flag) {
    case KIN_MAXITER_REACHED: return "Newton did not converge within max_iterations";
    case KIN_FIRST_SYSFUNC_ERR:
    case KIN_REPTD_SYSFUNC_ERR:
      return "the forces could not be evaluated (non-finite value or inverted element, det F <= 0)";
    case KIN_LSETUP_FAIL:
    case KIN_LSOLVE_FAIL:
    case KIN_LINSOLV_NO_RECOVERY:
      return "the tangent is singular (an unsupported rigid motion or a degenerate element)";
    case KIN_LINESEARCH_NONCONV:
    case KIN_LINESEARCH_BCFAIL: return "the line search could not reduce the residual";
    case KIN_MXNEWT_5X_EXCEEDED: return "five Newton steps in a row exceeded the maximum step length";
    default: return "KINSOL could not continue";
  }
}

// The engine's status of a failed KINSol.
SolveReport::Status StatusOf(int flag) {
  switch (flag) {
    case KIN_FIRST_SYSFUNC_ERR:
    case KIN_REPTD_SYSFUNC_ERR: return SolveReport::Status::kEvaluationFailed;
    case KIN_LSETUP_FAIL:
    case KIN_LSOLVE_FAIL:
    case KIN_LINSOLV_NO_RECOVERY: return SolveReport::Status::kSingular;
    default: return SolveReport::Status::kNoConvergence;
  }
}

// Largest n + m for which a singular tangent's free motion is found by a dense factorization.
constexpr int kMaxFreeMotionSize = 1500;
// Relative pivot threshold of that factorization, on the equilibrated matrix.
constexpr double kFreeMotionThreshold = 1e-9;

// The bodies that move in the null space of the statics tangent [K G^T; G 0] at (q, lambda) (a
// mechanism or an unsupported rigid motion), named, for the failure message; empty when the
// tangent is regular there or the model is too large for the dense factorization.
std::string FreeMotion(const Assembly& assembly, const Instant& at, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& lambda) {
  const int n = assembly.num_q(), m = assembly.num_lambda();
  if (n + m > kMaxFreeMotionSize) return {};
  EquationOfMotion eom(assembly);
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  eom.Evaluate(at, q, v);
  std::vector<double> kvals(static_cast<std::size_t>(assembly.qq_pattern().nnz()), 0.0);
  eom.AddTangent(at, q, v, lambda, 1.0, 0.0, 0.0, kvals);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + m, n + m);
  A.topLeftCorner(n, n) = Eigen::MatrixXd(SparseMatrix(View(assembly.qq_pattern(), kvals)));
  const Eigen::MatrixXd G = Eigen::MatrixXd(SparseMatrix(eom.G()));
  A.topRightCorner(n, m) = G.transpose();
  A.bottomLeftCorner(m, n) = G;
  // Symmetric equilibration: the stiffness (E A / L) and the constraint rows (1) differ by ten
  // orders of magnitude.
  Eigen::VectorXd scale(n + m);
  for (int i = 0; i < n + m; ++i) {
    const double largest = A.row(i).cwiseAbs().maxCoeff();
    scale(i) = largest > 0.0 ? 1.0 / std::sqrt(largest) : 1.0;
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(scale.asDiagonal() * A * scale.asDiagonal());
  lu.setThreshold(kFreeMotionThreshold);
  const Eigen::MatrixXd kernel = scale.asDiagonal() * lu.kernel();
  if (lu.dimensionOfKernel() == 0 || !kernel.allFinite()) return {};
  // Each node's share of the free motions (12 coordinates), each motion normalized.
  Eigen::VectorXd share = Eigen::VectorXd::Zero(n / kNodeDofs);
  for (Index k = 0; k < kernel.cols(); ++k) {
    const Eigen::VectorXd d = kernel.col(k).head(n);
    const double largest = d.cwiseAbs().maxCoeff();
    if (!(largest > 0.0)) continue;
    for (int node = 0; node < n / kNodeDofs; ++node) {
      share(node) = std::max(share(node), d.segment<kNodeDofs>(NodeDof(node, 0)).cwiseAbs().maxCoeff() / largest);
    }
  }
  const auto moves = [&](const std::vector<int>& nodes) {
    return std::any_of(nodes.begin(), nodes.end(), [&](int node) { return share(node) > 1e-6; });
  };
  std::string names;
  const Model& model = assembly.model();
  for (const Body& body : model.bodies()) {
    if (moves(body.nodes)) names += (names.empty() ? "" : ", ") + body.name;
  }
  for (const RigidBody& body : model.rigid_bodies()) {
    if (moves({body.node})) names += (names.empty() ? "" : ", ") + body.name;
  }
  if (names.empty()) return {};
  return "a mechanism: " + std::to_string(lu.dimensionOfKernel()) + " free motion(s) of " + names +
         " that nothing resists; support it, or run a dynamic analysis";
}

void Check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string(call) + " failed: " + sundials::KinsolFlagName(flag));
}

}  // namespace

void Validate(const StaticSettings& s) {
  RequireCount(s.load_steps >= 1, "load_steps", s.load_steps, ">= 1");
  RequireParameter(s.min_step_fraction > 0.0 && s.min_step_fraction <= 1.0, "min_step_fraction", s.min_step_fraction,
                   "", "in (0, 1]");
  RequireCount(s.max_iterations >= 1, "max_iterations", s.max_iterations, ">= 1");
  RequireParameter(s.tolerance > 0.0 && s.tolerance < 1.0, "tolerance", s.tolerance, "", "in (0, 1)");
  RequireParameter(true, "time", s.time, "s", "finite");
  RequireCount(s.max_steps >= 1, "max_steps", s.max_steps, ">= 1");
  RequireParameter(s.max_seconds > 0.0, "max_seconds", s.max_seconds, "s", "> 0", true);
}

StaticResult SolveStatics(const Assembly& assembly, const StaticSettings& settings, const Eigen::VectorXd* q_start) {
  Validate(settings);
  const Deadline deadline(settings.max_seconds, settings.started);
  const Model& model = assembly.model();
  const int n = assembly.num_q(), m = assembly.num_lambda();
  StaticProblem problem(assembly, settings.time);
  const Eigen::VectorXd q0 = q_start ? *q_start : model.reference();
  if (q0.size() != n)
    throw std::invalid_argument("statics: start vector has " + std::to_string(q0.size()) + " entries, expected " +
                                std::to_string(n));
  CheckConstraintRank(assembly, problem.at, q0);

  // Reference scales (docs/theory.md §6.5), scale-free: the length L, the start's largest
  // position magnitude X (a coordinate carries a round-off of eps X into every strain), the
  // load F at full value at the load time, and the residual floor
  // F_floor = kMinReferenceForce E A max(1, X / L). The residual is scaled by
  // F_ref = max(F, F_floor). A load so small that KINSOL would accept the start (its residual,
  // the load itself, within the floor) gets one Newton step at its own scale first: the model
  // moves by its linear response instead of not at all.
  const ReferenceScales scales = Scales(assembly, Instant{settings.time, 1.0});
  double X = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!IsSlope(i)) X = std::max(X, std::abs(q0(i)));
  }
  const double L_ref = scales.length, X_ref = std::max(L_ref, X);
  const double F_floor = kMinReferenceForce * scales.axial_stiffness * X_ref / L_ref;
  const double F_ref = std::max(scales.force, F_floor);
  const bool below_floor = scales.load > 0.0 && scales.load < kStallFactor * settings.tolerance * F_ref;

  // KINSOL objects.
  sundials::Context ctx;
  sundials::Vector u = sundials::MakeVector(n + m, ctx);
  sundials::Vector u_scale = sundials::MakeVector(n + m, ctx);
  sundials::Vector f_scale = sundials::MakeVector(n + m, ctx);
  {
    auto us = sundials::AsEigen(u_scale.get()), fs = sundials::AsEigen(f_scale.get());
    for (int i = 0; i < n; ++i) us(i) = IsSlope(i) ? 1.0 : 1.0 / X_ref;
    us.tail(m).setConstant(1.0 / F_ref);
    fs.head(n).setConstant(1.0 / F_ref);
    fs.tail(m).setConstant(1.0);
    auto x = sundials::AsEigen(u.get());
    x.head(n) = q0;
    x.tail(m).setZero();
  }
  sundials::Matrix J = sundials::MakeValuesMatrix(problem.kkt.values(), true, ctx);
  sundials::LinearSolver ls = sundials::MakeKlu(problem.kkt.pattern(), ctx);
  std::unique_ptr<void, KinsolDeleter> kin(KINCreate(ctx));
  if (!kin) throw std::runtime_error("KINCreate failed");
  Check(KINInit(kin.get(), ResidualCallback, u.get()), "KINInit");
  Check(KINSetUserData(kin.get(), &problem), "KINSetUserData");
  Check(KINSetErrHandlerFn(kin.get(), ErrorHandler, &problem), "KINSetErrHandlerFn");
  Check(KINSetPrintLevel(kin.get(), 0), "KINSetPrintLevel");
  Check(KINSetLinearSolver(kin.get(), ls.get(), J.get()), "KINSetLinearSolver");
  Check(KINSetJacFn(kin.get(), JacobianCallback), "KINSetJacFn");
  Check(KINSetFuncNormTol(kin.get(), settings.tolerance), "KINSetFuncNormTol");
  Check(KINSetScaledStepTol(kin.get(), kScaledStepTolerance), "KINSetScaledStepTol");
  Check(KINSetMaxSetupCalls(kin.get(), 1), "KINSetMaxSetupCalls");
  Check(KINSetNumMaxIters(kin.get(), settings.max_iterations), "KINSetNumMaxIters");

  StaticResult result;
  result.q = q0;
  result.lambda = Eigen::VectorXd::Zero(m);
  const double nominal = 1.0 / settings.load_steps;
  double s = 0.0, ds = nominal;
  Eigen::VectorXd accepted = sundials::AsEigen(u.get());
  Eigen::VectorXd residual(n + m);
  std::string last_flag = "KIN_SUCCESS";
  // Load steps: s -> min(s + ds, 1); a failed step restores the last state and halves ds.
  long attempts = 0;
  while (s < 1.0) {
    // Bounds: the stop request, wall time and load-step attempts.
    const std::string stopped = "statics stopped at load factor " + FormatNumber(s) + ": ";
    if (const StopCause cause = deadline.Check(); cause != StopCause::kNone) {
      const long iterations = result.report.iterations;
      result.report =
          StoppedReport(deadline, cause, stopped, " after " + std::to_string(attempts) + " load-step attempts");
      result.report.iterations = iterations;
      break;
    }
    if (attempts >= settings.max_steps) {
      result.report.status = SolveReport::Status::kStepLimit;
      result.report.flag = "MAX_STEPS";
      result.report.message =
          stopped + "step limit max_steps = " + std::to_string(settings.max_steps) + " load-step attempts reached";
      break;
    }
    ++attempts;
    // The last increment lands exactly on 1 (no sliver step from accumulated round-off).
    const double target = (1.0 - (s + ds) <= 1e-12) ? 1.0 : s + ds;
    problem.at.scale = target;
    problem.last_error.clear();
    long pre_iterations = 0;  // the one Newton step at the load's scale
    if (below_floor) {
      // One Newton step with the residual scaled by the load (KINSOL ends it as
      // KIN_MAXITER_REACHED with u at the Newton iterate; a failed evaluation leaves u as it was
      // for the solve below to report).
      sundials::AsEigen(f_scale.get()).head(n).setConstant(1.0 / (target * scales.load));
      Check(KINSetNumMaxIters(kin.get(), 1), "KINSetNumMaxIters");
      KINSol(kin.get(), u.get(), KIN_NONE, u_scale.get(), f_scale.get());
      long iters = 0;
      Check(KINGetNumNonlinSolvIters(kin.get(), &iters), "KINGetNumNonlinSolvIters");
      result.report.iterations += iters;
      pre_iterations = iters;
      sundials::AsEigen(f_scale.get()).head(n).setConstant(1.0 / F_ref);
      Check(KINSetNumMaxIters(kin.get(), settings.max_iterations), "KINSetNumMaxIters");
    }
    const int flag =
        KINSol(kin.get(), u.get(), settings.line_search ? KIN_LINESEARCH : KIN_NONE, u_scale.get(), f_scale.get());
    long iters = 0;
    double fnorm = 0.0;
    Check(KINGetNumNonlinSolvIters(kin.get(), &iters), "KINGetNumNonlinSolvIters");
    Check(KINGetFuncNorm(kin.get(), &fnorm), "KINGetFuncNorm");
    result.report.iterations += iters;
    const bool converged = flag == KIN_SUCCESS || flag == KIN_INITIAL_GUESS_OK ||
                           (flag == KIN_STEP_LT_STPTOL && fnorm <= kStallFactor * settings.tolerance);
    last_flag = sundials::KinsolFlagName(flag);
    if (converged) {
      problem.Unpack(u.get());
      problem.Residual(residual);
      s = target;
      accepted = sundials::AsEigen(u.get());
      result.steps.push_back({s, iters + pre_iterations, residual.cwiseAbs().maxCoeff()});
      ds = std::min(nominal, 2.0 * ds);
      continue;
    }
    // Failed: back to the last accepted state, bisect the increment.
    sundials::AsEigen(u.get()) = accepted;
    ds *= 0.5;
    if (ds < settings.min_step_fraction) {
      result.report.status = StatusOf(flag);
      result.report.flag = last_flag;
      // A singular tangent: name the bodies of its free motion.
      const std::string free = result.report.status == SolveReport::Status::kSingular
                                   ? FreeMotion(assembly, problem.at, accepted.head(n), accepted.tail(m))
                                   : std::string();
      result.report.message =
          "statics did not converge beyond load factor " + FormatNumber(s) + ": the step to " + FormatNumber(target) +
          " failed (" + last_flag + ": " + (free.empty() ? Describe(flag) : free) +
          (problem.last_error.empty() ? "" : "; " + problem.last_error) +
          ") and bisection reached the minimum increment " + FormatNumber(settings.min_step_fraction);
      break;
    }
  }
  result.load_factor = s;
  result.q = accepted.head(n);
  result.lambda = accepted.tail(m);
  if (s >= 1.0) {
    result.report.status = SolveReport::Status::kSuccess;
    result.report.flag = last_flag;
    result.report.residual_norm = result.steps.empty() ? 0.0 : result.steps.back().residual_norm;
    result.report.message = "converged in " + std::to_string(result.steps.size()) + " load steps, " +
                            std::to_string(result.report.iterations) + " Newton iterations";
  } else if (!result.steps.empty()) {
    result.report.residual_norm = result.steps.back().residual_norm;
  }
  return result;
}

}  // namespace ancf
