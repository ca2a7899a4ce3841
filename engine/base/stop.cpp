// The stop request and the wall-time limit (see stop.hpp).
#include "engine/base/stop.hpp"

#include <atomic>
#include <csignal>

#include "engine/base/format.hpp"

namespace ancf {
namespace {

// Lock-free, so that a signal handler may set it.
std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

}  // namespace

void RequestStop(int signal) noexcept {
  int none = 0;
  stop_signal.compare_exchange_strong(none, signal);
}

int StopRequested() noexcept { return stop_signal.load(); }

void ClearStopRequest() noexcept { stop_signal.store(0); }

std::string SignalName(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal);
}

Deadline::Deadline(double max_seconds, Clock::time_point started)
    : start_(started == Clock::time_point{} ? Clock::now() : started), max_seconds_(max_seconds) {}

double Deadline::elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

StopCause Deadline::Check() const {
  if (StopRequested() != 0) return StopCause::kInterrupted;
  if (elapsed() > max_seconds_) return StopCause::kTimeLimit;
  return StopCause::kNone;
}

std::string Deadline::Describe(StopCause cause) const {
  if (cause == StopCause::kInterrupted) return "interrupted by " + SignalName(StopRequested());
  return "wall-time limit max_seconds = " + FormatNumber(max_seconds_) + " s reached";
}

SolveReport StoppedReport(const Deadline& deadline, StopCause cause, const std::string& prefix,
                          const std::string& suffix) {
  SolveReport report;
  const bool interrupted = cause == StopCause::kInterrupted;
  report.status = interrupted ? SolveReport::Status::kInterrupted : SolveReport::Status::kTimeLimit;
  report.flag = interrupted ? "INTERRUPTED" : "MAX_SECONDS";
  report.message = prefix + deadline.Describe(cause) + suffix;
  return report;
}

}  // namespace ancf
