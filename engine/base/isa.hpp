// The instruction set of the process's compute kernels. The portable build compiles each
// kernel (the element kernel, engine/element/kernel.hpp; the dense-block LU,
// engine/linalg/block_lu.hpp) once per instruction set: for the x86-64 baseline (sse2), for
// AVX2 with FMA (avx2) and for AVX-512 (avx512); a -DANCFDAE_NATIVE=ON build compiles one copy,
// for the build machine (native). One set is chosen per process, for every kernel: the one the
// environment variable ANCFDAE_ISA names (auto or unset: the best this CPU runs).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

namespace ancf::isa {

// The sets of this build, best first; every kernel lists its copies in this order.
std::span<const std::string_view> Built();
// Whether this CPU (and its operating system) runs the copies of Built()[i].
bool Runs(std::size_t i);
// The index into Built() of this process's set, chosen on the first call. Throws
// InvalidParameter ("ANCFDAE_ISA") when the variable names no set of this build or one this CPU
// cannot run.
std::size_t Active();
// "avx512, avx2, sse2": the sets of this build.
std::string Names();

}  // namespace ancf::isa
