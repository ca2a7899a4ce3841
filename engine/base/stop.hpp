// Stopping a run before its end (docs/reliability.md, section 4.3): a wall-time budget counted from
// a given start (so that an executable's model build counts against it too), and a process-wide
// stop request that a signal handler sets and every solver polls between its steps (load steps,
// time steps, IDA's residuals), ending the run with everything computed so far.
#pragma once

#include <chrono>
#include <limits>
#include <string>

#include "engine/base/solve_report.hpp"

namespace ancf {

using Clock = std::chrono::steady_clock;

// The stop request, by signal number (SIGINT, SIGTERM; any positive number for a caller that is
// not a signal handler). Async-signal-safe. The first request is kept until cleared.
void RequestStop(int signal) noexcept;
// The signal of the pending request, 0 when none.
int StopRequested() noexcept;
void ClearStopRequest() noexcept;
// "SIGINT", "SIGTERM", or "signal N".
std::string SignalName(int signal);

enum class StopCause { kNone, kTimeLimit, kInterrupted };

// A wall-time limit of max_seconds [s] (infinite: none) from started (the epoch, a
// default-constructed time point: from the construction of the Deadline), with the stop request.
class Deadline {
 public:
  explicit Deadline(double max_seconds = std::numeric_limits<double>::infinity(), Clock::time_point started = {});
  // Interrupted (a stop request) before time limit (the budget used up), else none.
  StopCause Check() const;
  double elapsed() const;  // [s] since the start
  double max_seconds() const { return max_seconds_; }
  // The reason in words for a cause other than none: "wall-time limit max_seconds = X s reached"
  // or "interrupted by SIGINT".
  std::string Describe(StopCause cause) const;

 private:
  Clock::time_point start_;
  double max_seconds_;
};

// The report of a run that cause stopped: status time-limit (flag MAX_SECONDS) or interrupted
// (flag INTERRUPTED), message prefix + deadline.Describe(cause) + suffix.
SolveReport StoppedReport(const Deadline& deadline, StopCause cause, const std::string& prefix,
                          const std::string& suffix);

}  // namespace ancf
