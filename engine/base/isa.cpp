// The choice of the kernels' instruction set (see isa.hpp).
#include "engine/base/isa.hpp"

#include <cstdlib>

#include "engine/base/errors.hpp"

namespace ancf::isa {
namespace {

#ifdef ANCFDAE_KERNEL_NATIVE
constexpr std::string_view kBuilt[] = {"native"};
#else
constexpr std::string_view kBuilt[] = {"avx512", "avx2", "sse2"};
#endif

// Whether this CPU (and its operating system, which must save the wider registers: the
// builtins check that too) runs code compiled with the flags of engine/CMakeLists.txt.
bool CpuRuns(std::string_view isa) {
  __builtin_cpu_init();
  if (isa == "avx512") {
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx2") &&
           __builtin_cpu_supports("fma");
  }
  if (isa == "avx2") return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return true;  // sse2 is the x86-64 baseline; native runs on the machine that built it
}

std::size_t Choose() {
  const char* requested = std::getenv("ANCFDAE_ISA");
  const std::string name = requested ? requested : "";
  const auto built = Built();
  if (name.empty() || name == "auto") {
    for (std::size_t i = 0; i < built.size(); ++i) {
      if (Runs(i)) return i;
    }
  }
  for (std::size_t i = 0; i < built.size(); ++i) {
    if (built[i] != name) continue;
    if (Runs(i)) return i;
    throw InvalidParameter("ANCFDAE_ISA", "ANCFDAE_ISA = " + name +
                                              ": this CPU does not run that instruction set; must be auto or "
                                              "one it runs (this build has " +
                                              Names() + ")");
  }
  throw InvalidParameter("ANCFDAE_ISA",
                         "ANCFDAE_ISA = " + name + ": no such kernel; must be auto or one of " + Names());
}

}  // namespace

std::span<const std::string_view> Built() { return kBuilt; }

bool Runs(std::size_t i) {
  static const struct List {
    bool runs[sizeof(kBuilt) / sizeof(kBuilt[0])];
    List() {
      for (std::size_t k = 0; k < sizeof(kBuilt) / sizeof(kBuilt[0]); ++k) runs[k] = CpuRuns(kBuilt[k]);
    }
  } list;
  return i < Built().size() && list.runs[i];
}

std::size_t Active() {
  static const std::size_t active = Choose();
  return active;
}

std::string Names() {
  std::string names;
  for (std::string_view isa : Built()) names += (names.empty() ? "" : ", ") + std::string(isa);
  return names;
}

}  // namespace ancf::isa
