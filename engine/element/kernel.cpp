// The choice of the element kernel's copy (see kernel.hpp).
#include "engine/element/kernel.hpp"

#include <cstdlib>
#include <string>

#include "engine/base/errors.hpp"

namespace ancf::kernel {

// The copies (kernel_<isa>.cpp), each in its own namespace.
#ifdef ANCFDAE_KERNEL_NATIVE
namespace native {
double Evaluate(const Element& el, const Request& r);
}
#else
namespace sse2 {
double Evaluate(const Element& el, const Request& r);
}
namespace avx2 {
double Evaluate(const Element& el, const Request& r);
}
namespace avx512 {
double Evaluate(const Element& el, const Request& r);
}
#endif

namespace {

#ifdef ANCFDAE_KERNEL_NATIVE
constexpr Kernel kCopies[] = {{"native", &native::Evaluate}};
#else
constexpr Kernel kCopies[] = {{"avx512", &avx512::Evaluate}, {"avx2", &avx2::Evaluate}, {"sse2", &sse2::Evaluate}};
#endif
constexpr int kNumCopies = static_cast<int>(sizeof(kCopies) / sizeof(kCopies[0]));

// Whether this CPU (and its operating system, which must save the wider registers: the
// builtins check that too) runs the copy compiled with the flags of engine/CMakeLists.txt.
bool Runs(std::string_view isa) {
  __builtin_cpu_init();
  if (isa == "avx512") {
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx2") &&
           __builtin_cpu_supports("fma");
  }
  if (isa == "avx2") return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return true;  // sse2 is the x86-64 baseline; native runs on the machine that built it
}

std::string Names() {
  std::string names;
  for (const Kernel& k : kCopies) names += (names.empty() ? "" : ", ") + std::string(k.isa);
  return names;
}

const Kernel& Choose() {
  const char* requested = std::getenv("ANCFDAE_ISA");
  const std::string name = requested ? requested : "";
  if (name.empty() || name == "auto") {
    for (const Available& a : Kernels()) {
      if (a.runs) return *a.kernel;
    }
  }
  for (const Available& a : Kernels()) {
    if (a.kernel->isa != name) continue;
    if (a.runs) return *a.kernel;
    throw InvalidParameter("ANCFDAE_ISA", "ANCFDAE_ISA = " + name +
                                              ": this CPU does not run that instruction set; must be auto or "
                                              "one it runs (this build has " +
                                              Names() + ")");
  }
  throw InvalidParameter("ANCFDAE_ISA",
                         "ANCFDAE_ISA = " + name + ": no such kernel; must be auto or one of " + Names());
}

}  // namespace

std::span<const Available> Kernels() {
  static const struct List {
    Available items[kNumCopies];
    List() {
      for (int i = 0; i < kNumCopies; ++i) items[i] = {&kCopies[i], Runs(kCopies[i].isa)};
    }
  } list;
  return list.items;
}

const Kernel& ActiveKernel() {
  static const Kernel& active = Choose();
  return active;
}

std::string KernelDescription() { return std::string(ActiveKernel().isa) + " (of " + Names() + ")"; }

}  // namespace ancf::kernel
