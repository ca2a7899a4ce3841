// Thread-count setting of the element loops (see threads.hpp).
#include "engine/assembly/threads.hpp"

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>

#ifdef ANCFDAE_HAVE_OPENMP
#include <omp.h>
#endif

namespace ancf {
namespace {
std::atomic<int> requested_threads{0};
}  // namespace

int MaxElementThreads() {
  const unsigned hardware = std::thread::hardware_concurrency();
  return kThreadsPerHardwareThread * static_cast<int>(hardware > 0 ? hardware : 1);
}

void SetElementThreads(int n) {
  if (n < 0) throw std::invalid_argument("threads = " + std::to_string(n) + ": must be >= 0 (0 = automatic)");
  if (n > MaxElementThreads()) {
    throw std::invalid_argument(
        "threads = " + std::to_string(n) + ": must be <= " + std::to_string(MaxElementThreads()) + " (" +
        std::to_string(kThreadsPerHardwareThread) + " x the " +
        std::to_string(std::max(1u, std::thread::hardware_concurrency())) + " hardware threads)");
  }
  requested_threads = n;
}

int RequestedElementThreads() { return requested_threads; }

int ResolvedElementThreads() {
#ifdef ANCFDAE_HAVE_OPENMP
  const int n = requested_threads;
  return n > 0 ? n : std::min(omp_get_max_threads(), MaxElementThreads());
#else
  return 1;
#endif
}

bool HaveOpenMp() {
#ifdef ANCFDAE_HAVE_OPENMP
  return true;
#else
  return false;
#endif
}

}  // namespace ancf
