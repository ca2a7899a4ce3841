// The outcome of every analysis (docs/reliability.md): solver outcomes are values, not
// exceptions. The status says what happened in the engine's terms; the solver's own flag name
// (KIN_MAXITER_REACHED, IDA_CONV_FAIL, NEWTON_FAIL, ...) stays as detail.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <string_view>

#include "engine/base/names.hpp"

namespace ancf {

struct SolveReport {
  enum class Status {
    kSuccess,           // the analysis reached its end
    kNoConvergence,     // a Newton iteration, an error test or an eigen solver did not converge
    kEvaluationFailed,  // the forces could not be evaluated: non-finite values, an inverted element
    kSingular,          // a singular iteration matrix or shifted operator
    kStepLimit,         // max_steps (time steps or load-step attempts) reached
    kTimeLimit,         // max_seconds of wall time reached
    kInterrupted,       // stopped from outside
  };
  Status status = Status::kNoConvergence;                           // until the solver reports otherwise
  long iterations = 0;                                              // Newton iterations in all
  double residual_norm = std::numeric_limits<double>::quiet_NaN();  // max-norm, unscaled
  std::string message;  // the reason in words when failed; a short summary otherwise
  std::string flag;     // the solver's own return-flag name (KIN_SUCCESS, IDA_CONV_FAIL, ...)

  bool ok() const { return status == Status::kSuccess; }
};

inline constexpr std::array<Named<SolveReport::Status>, 7> kStatusNames{
    {{SolveReport::Status::kSuccess, "success"},
     {SolveReport::Status::kNoConvergence, "no-convergence"},
     {SolveReport::Status::kEvaluationFailed, "evaluation-failed"},
     {SolveReport::Status::kSingular, "singular"},
     {SolveReport::Status::kStepLimit, "step-limit"},
     {SolveReport::Status::kTimeLimit, "time-limit"},
     {SolveReport::Status::kInterrupted, "interrupted"}}};
inline std::string_view ToString(SolveReport::Status status) { return NameOf(kStatusNames, status); }

}  // namespace ancf
