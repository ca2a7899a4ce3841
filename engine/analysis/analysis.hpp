// One analysis of a model and its run (docs/theory.md §6.2): the analysis type with the settings
// of its solver, as a model file gives them, and RunAnalysis, which hands them to statics
// (KINSOL with load stepping), an integrator (IDA on the GGL residual, or the generalized-alpha
// family) or the modal analysis (about the reference, or about a static equilibrium).
#pragma once

#include <array>
#include <string_view>

#include <string>

#include "engine/base/names.hpp"
#include "engine/dynamics/generalized_alpha.hpp"
#include "engine/dynamics/ida_integrator.hpp"
#include "engine/modal/modal.hpp"
#include "engine/statics/statics.hpp"

namespace ancf {

enum class AnalysisType { kStatic, kDynamic, kModal };
inline constexpr std::array<Named<AnalysisType>, 3> kAnalysisTypeNames{
    {{AnalysisType::kStatic, "static"}, {AnalysisType::kDynamic, "dynamic"}, {AnalysisType::kModal, "modal"}}};
inline std::string_view ToString(AnalysisType type) { return NameOf(kAnalysisTypeNames, type); }

// The integrator of a dynamic analysis: IDA, or a scheme of the built-in stepper.
enum class Integrator { kIda, kGeneralizedAlpha, kNewmark, kHht };
inline constexpr std::array<Named<Integrator>, 4> kIntegratorNames{
    {{Integrator::kIda, "ida"},
     {Integrator::kGeneralizedAlpha, "generalized-alpha"},
     {Integrator::kNewmark, "newmark"},
     {Integrator::kHht, "hht"}}};
inline std::string_view ToString(Integrator integrator) { return NameOf(kIntegratorNames, integrator); }
// Throws InvalidParameter(key) naming the value and the choices.
inline Integrator ParseIntegrator(std::string_view name, std::string_view key = "integrator") {
  return ValueNamed(kIntegratorNames, name, key);
}

// The scheme of the built-in stepper that a non-IDA integrator names (generalized-alpha for IDA).
AlphaScheme SchemeOf(Integrator integrator);

// What to do with redundant constraint equations at the start: remove them (and report which),
// or stop with bad input.
enum class Redundant { kRemove, kError };
inline constexpr std::array<Named<Redundant>, 2> kRedundantNames{
    {{Redundant::kRemove, "remove"}, {Redundant::kError, "error"}}};
inline std::string_view ToString(Redundant r) { return NameOf(kRedundantNames, r); }

struct Analysis {
  AnalysisType type = AnalysisType::kStatic;
  // The start: assemble (move a violated start to the nearest consistent configuration instead
  // of rejecting it) and what to do with redundant equations.
  bool assemble = false;
  Redundant redundant = Redundant::kRemove;
  StaticSettings statics;  // static, and the prestress of a prestressed modal analysis
  Integrator integrator = Integrator::kIda;
  DynamicSettings dynamic;
  IdaSettings ida;
  GeneralizedAlphaSettings alpha;  // its scheme is the integrator's (RunAnalysis sets it)
  ModalSettings modal;
  bool prestress = false;  // modal about the static equilibrium under the loads (settings: statics)
};

// The settings the analysis uses, each in range, and a step dt of the built-in stepper not
// longer than t_end - t0. Throws InvalidParameter with the model file's key ("dt", "rtol",
// "prestress.load_steps").
void Validate(const Analysis& analysis);

// Whether a converged static equilibrium is stable: the lowest kStabilityModes modes of the
// constrained tangent about it (K phi = omega^2 M phi on the constraints' null space: M is
// positive definite, so the signs of omega^2 are those of the constrained stiffness'
// eigenvalues); negative ones are unstable directions (a compressive load past buckling).
inline constexpr int kStabilityModes = 6;
struct Stability {
  bool checked = false;          // statics converged and the eigen solver succeeded
  bool stable = true;            // no negative eigenvalue among the lowest kStabilityModes
  int negative_eigenvalues = 0;  // among them
  double lowest_omega2 = 0.0;    // [1/s^2] the lowest omega^2
  std::string message;           // when not checked: why
};

struct AnalysisResult {
  AnalysisType type = AnalysisType::kStatic;
  Stability stability;     // static, after convergence
  bool prestress = false;  // a modal analysis about a static equilibrium
  StaticResult statics;    // static; the prestress of a prestressed modal analysis
  Trajectory trajectory;   // dynamic
  ModalResult modes;       // modal (not computed when the prestress failed)
  // The report that decides the outcome: the analysis', or the failed prestress'.
  const SolveReport& report() const;
};

// Runs the analysis on the assembly's model from its reference configuration (dynamics: at
// rest, unless analysis.dynamic gives q0, v0). on_sample receives each dynamic sample as it is
// computed.
AnalysisResult RunAnalysis(const Assembly& assembly, const Analysis& analysis, const SampleCallback& on_sample = {});

// The stability of a converged static equilibrium (see Stability); RunAnalysis calls it after
// every converged static analysis.
Stability CheckStability(const Assembly& assembly, const StaticResult& equilibrium);

}  // namespace ancf
