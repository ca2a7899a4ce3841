// The outcome of every analysis (DESIGN §1.2, §1.5): solver outcomes are values, not exceptions.
#pragma once

#include <limits>
#include <string>

namespace ancf {

struct SolveReport {
  enum class Status { kSuccess, kFailed };
  Status status = Status::kFailed;
  long iterations = 0;                                             // Newton iterations in all
  double residual_norm = std::numeric_limits<double>::quiet_NaN();  // max-norm, unscaled
  std::string message;  // the reason in words when failed; a short summary otherwise
  std::string flag;     // the solver's own return-flag name (KIN_SUCCESS, IDA_CONV_FAIL, ...)

  bool ok() const { return status == Status::kSuccess; }
};

}  // namespace ancf
