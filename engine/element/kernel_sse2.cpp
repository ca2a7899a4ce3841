// The element kernel for the x86-64 baseline, SSE2 (see kernel.hpp): its own namespace, and Eigen under its
// own name.
#define ANCFDAE_KERNEL_NAMESPACE sse2
#define Eigen ancf_eigen_sse2
#include "engine/element/kernel_isa.inc"
