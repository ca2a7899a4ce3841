// Thread-count setting of the element loops (see threads.hpp).
#include "engine/assembly/threads.hpp"

#include <atomic>
#include <stdexcept>
#include <string>

#ifdef ANCFDAE_HAVE_OPENMP
#include <omp.h>
#endif

namespace ancf {
namespace {
std::atomic<int> requested_threads{0};
}  // namespace

void SetElementThreads(int n) {
  if (n < 0) throw std::invalid_argument("threads = " + std::to_string(n) + ": must be >= 0 (0 = automatic)");
  requested_threads = n;
}

int RequestedElementThreads() { return requested_threads; }

int ResolvedElementThreads() {
#ifdef ANCFDAE_HAVE_OPENMP
  const int n = requested_threads;
  return n > 0 ? n : omp_get_max_threads();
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
