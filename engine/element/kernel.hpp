// The element kernel behind BeamElement's force, tangent and energy, compiled once per
// instruction set and chosen once per process (runtime dispatch on the CPU's features).
//
// The portable build compiles element/kernel_isa.inc three times: for the x86-64 baseline
// (SSE2), for AVX2 with FMA, and for AVX-512. Each copy lives in its own namespace
// (ancf::kernel::sse2, ...) and includes Eigen under its own namespace name too (the macro
// Eigen is defined before Eigen's headers), so that no template instantiated with one
// instruction set can be merged by the linker with another's; the test kernel_symbols checks
// the objects for that. This interface therefore holds no Eigen type: plain arrays only.
// A -DANCFDAE_NATIVE=ON build compiles one copy, for the build machine ("native").
//
// ActiveKernel() takes the best copy this CPU runs, or the one the environment variable
// ANCFDAE_ISA names (sse2, avx2, avx512, native; auto or unset: the best). Results are bitwise
// reproducible for one choice on one machine; copies differ by round-off (FMA contractions,
// vector widths).
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace ancf::kernel {

// Gauss points are stored in blocks of P points in structure-of-arrays form, so that the kernel
// evaluates F, S and the force at a whole block with a few fixed-size products and array
// operations; the last block is padded with zero-weight points. The stiffness rule uses blocks
// of kBlockPoints, the enhanced formulation's points on the beam axis (one per axial Gauss
// point, 1 to 6) blocks of kAxisBlockPoints, so that the axis law does not work on a block of
// mostly padding.
inline constexpr int kBlockPoints = 16;
inline constexpr int kAxisBlockPoints = 4;
// (internal linkage: no symbol shared by the copies, see kernel_symbols)
static constexpr int kAxisRow[8] = {0, 0, 1, 2, 0, 0, 1, 2};

// One block: d(a P + g, k) = dN_k/dX_a at point g, column-major 3P x 8 (the gradients of
// docs/theory.md §3.1, or the published model-II derivatives); w = weight x det J0 [m^3] (0
// for padding); c0 = the reference metric F0^T F0 as [C11, C22, C33, C23, C13, C12],
// column-major P x 6. Aligned for the widest vectors.
template <int P>
struct Points {
  alignas(64) double d[3 * P * 8];
  alignas(64) double w[P];
  alignas(64) double c0[6 * P];
  int count = 0;  // real points in this block
};

// A St. Venant-Kirchhoff-type law S = lambda tr(E) I + 2 M o E (M symmetric, o the entry-wise
// product). M = sigma u u^T + diag(d) gives the tangent one Gram term (sigma = 0: none) and the
// packed coefficients M + diag(d) (see kernel_isa.inc).
struct Law {
  double lambda = 0.0;
  double m[3][3] = {};
  double sigma = 0.0;
  double u[3] = {};
  double packed[3][3] = {};
};

// What the kernel integrates: the stiffness rule's blocks with `full` (the isotropic law, or
// the enhanced formulation's D0), and for the enhanced formulation the axis blocks with `axis`
// (Dv); Kelvin-Voigt damping alpha [s] (0: none).
// straight_axis: at every axis point d has the sparse form of a straight element along x,
// dN_k/dX_a = 0 unless a = kAxisRow[k] (N_1, N_2, N_5, N_6 vary along x only, N_3, N_7 along y,
// N_4, N_8 along z), and the axis law's M is diagonal; the kernel then integrates the axis law
// in that sparse form (EvaluateStraightAxis). Otherwise through the blocks.
// straight_blocks: at every point of both rules dN_k/dX_a = 0 for a = 1, 2 unless
// a = kAxisRow[k] (a straight element along x, any taper: N_3, N_7 vary in y and x only, N_4,
// N_8 in z and x, the others in x); the anisotropic law's packed term then skips the zeros.
struct Element {
  const Points<kBlockPoints>* blocks = nullptr;
  int num_blocks = 0;
  const Points<kAxisBlockPoints>* axis_blocks = nullptr;
  int num_axis_blocks = 0;
  bool straight_axis = false;
  bool straight_blocks = false;
  bool isotropic = true;
  const Law* full = nullptr;
  const Law* axis = nullptr;
  double alpha = 0.0;
};

// e, v: 24 coordinates and velocities (node-major; v == nullptr: no damping stress).
// Adds f += force [N], H += wK d/de + wC d/dv (24 x 24 column-major) and sets *U = elastic
// strain energy [J], for the non-null outputs.
struct Request {
  const double* e = nullptr;
  const double* v = nullptr;
  double wK = 0.0;
  double wC = 0.0;
  double* f = nullptr;
  double* H = nullptr;
  double* U = nullptr;
};

// Returns the smallest det F over the Gauss points (<= 0: the element has inverted).
using EvaluateFunction = double (*)(const Element&, const Request&);

struct Kernel {
  std::string_view isa;  // sse2, avx2, avx512 or native
  EvaluateFunction evaluate;
};

// The copies this build has, best first, and whether this CPU runs each.
struct Available {
  const Kernel* kernel;
  bool runs;
};
std::span<const Available> Kernels();

// The kernel of this process (see above). Throws InvalidParameter ("ANCFDAE_ISA") when the
// variable names no copy of this build or one this CPU cannot run.
const Kernel& ActiveKernel();
// "avx512 (of sse2, avx2, avx512)": the active copy and those this build has.
std::string KernelDescription();

}  // namespace ancf::kernel
