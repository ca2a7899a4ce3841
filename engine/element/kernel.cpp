// The choice of the element kernel's copy (see kernel.hpp).
#include "engine/element/kernel.hpp"

#include <string>

#include "engine/base/isa.hpp"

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

}  // namespace

std::span<const Available> Kernels() {
  static const struct List {
    Available items[kNumCopies];
    List() {
      // kCopies are listed as isa::Built().
      for (int i = 0; i < kNumCopies; ++i) items[i] = {&kCopies[i], isa::Runs(static_cast<std::size_t>(i))};
    }
  } list;
  return list.items;
}

const Kernel& ActiveKernel() {
  static const Kernel& active = kCopies[isa::Active()];
  return active;
}

std::string KernelDescription() { return std::string(ActiveKernel().isa) + " (of " + isa::Names() + ")"; }

}  // namespace ancf::kernel
