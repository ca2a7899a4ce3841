// Validation and dispatch of an analysis (see analysis.hpp).
#include "engine/analysis/analysis.hpp"

#include <algorithm>
#include <cmath>

#include "engine/base/errors.hpp"
#include "engine/base/format.hpp"

namespace ancf {

AlphaScheme SchemeOf(Integrator integrator) {
  switch (integrator) {
    case Integrator::kNewmark: return AlphaScheme::kNewmark;
    case Integrator::kHht: return AlphaScheme::kHht;
    case Integrator::kGeneralizedAlpha:
    case Integrator::kIda: break;
  }
  return AlphaScheme::kGeneralizedAlpha;
}

void Validate(const Analysis& a) {
  switch (a.type) {
    case AnalysisType::kStatic: Validate(a.statics); return;
    case AnalysisType::kDynamic:
      // Every integrator's settings, whichever runs: a value out of range is bad input even when
      // this run ignores it (the executables warn about an option given for another integrator).
      Validate(a.dynamic);
      Validate(a.ida);
      Validate(a.alpha);
      RequireParameter(a.ida.min_step <= a.dynamic.t_end - a.dynamic.t0, "min_step", a.ida.min_step, "s",
                       "<= t_end - t0 = " + FormatNumber(a.dynamic.t_end - a.dynamic.t0) + " s");
      if (a.integrator != Integrator::kIda) {
        RequireParameter(a.alpha.dt <= a.dynamic.t_end - a.dynamic.t0, "dt", a.alpha.dt, "s",
                         "<= t_end - t0 = " + FormatNumber(a.dynamic.t_end - a.dynamic.t0) + " s");
        RequireResolvable(a.dynamic, a.alpha.dt, "dt");
      }
      return;
    case AnalysisType::kModal:
      Validate(a.modal);
      if (a.prestress) WithinObject("prestress", [&]() { Validate(a.statics); });
      return;
  }
}

const SolveReport& AnalysisResult::report() const {
  switch (type) {
    case AnalysisType::kStatic: return statics.report;
    case AnalysisType::kDynamic: return trajectory.report;
    case AnalysisType::kModal: break;
  }
  return prestress && !statics.report.ok() ? statics.report : modes.report;
}

Stability CheckStability(const Assembly& assembly, const StaticResult& equilibrium) {
  Stability s;
  ModalSettings settings;
  settings.modes = std::min(kStabilityModes, std::max(1, assembly.num_q() - assembly.num_lambda()));
  // Rigid modes (an unsupported direction that statics still solved) count as neutral, not
  // unstable; only omega^2 clearly below zero does.
  const ModalResult modes = ComputeModes(assembly, equilibrium.q, equilibrium.lambda, settings);
  if (!modes.report.ok() || modes.modes.empty()) {
    s.message = "stability not checked: " + modes.report.message;
    return s;
  }
  s.checked = true;
  s.lowest_omega2 = modes.modes.front().omega_rad_s * std::abs(modes.modes.front().omega_rad_s);
  for (const Mode& m : modes.modes) s.negative_eigenvalues += m.kind == ModeKind::kUnstable ? 1 : 0;
  s.stable = s.negative_eigenvalues == 0;
  return s;
}

AnalysisResult RunAnalysis(const Assembly& assembly, const Analysis& a, const SampleCallback& on_sample) {
  Validate(a);
  AnalysisResult result;
  result.type = a.type;
  result.prestress = a.type == AnalysisType::kModal && a.prestress;
  const Model& model = assembly.model();
  switch (a.type) {
    case AnalysisType::kStatic:
      result.statics = SolveStatics(assembly, a.statics);
      if (result.statics.report.ok()) result.stability = CheckStability(assembly, result.statics);
      break;
    case AnalysisType::kDynamic: {
      DynamicSettings dynamic = a.dynamic;
      dynamic.assemble = a.assemble;
      if (a.integrator == Integrator::kIda) {
        result.trajectory = IntegrateIda(assembly, dynamic, a.ida, on_sample);
      } else {
        GeneralizedAlphaSettings alpha = a.alpha;
        alpha.scheme = SchemeOf(a.integrator);
        result.trajectory = IntegrateGeneralizedAlpha(assembly, dynamic, alpha, on_sample);
      }
      break;
    }
    case AnalysisType::kModal: {
      // About the reference, or about the static equilibrium under the loads.
      Eigen::VectorXd q = model.reference(), lambda = Eigen::VectorXd::Zero(assembly.num_lambda());
      if (a.prestress) {
        result.statics = SolveStatics(assembly, a.statics);
        if (!result.statics.report.ok()) break;
        q = result.statics.q;
        lambda = result.statics.lambda;
      }
      // The wall-time limit and the stop request between the prestress and the eigen solve (which
      // is not interrupted once begun).
      const Deadline deadline(a.statics.max_seconds, a.statics.started);
      if (const StopCause cause = deadline.Check(); cause != StopCause::kNone) {
        result.modes.report = StoppedReport(deadline, cause, "modal analysis not begun: ", "");
        break;
      }
      result.modes = ComputeModes(assembly, q, lambda, a.modal);
      break;
    }
  }
  return result;
}

}  // namespace ancf
