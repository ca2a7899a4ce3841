// The element kernel for AVX2 with FMA (see kernel.hpp): its own namespace, and Eigen under its
// own name.
#define ANCFDAE_KERNEL_NAMESPACE avx2
#define Eigen ancf_eigen_avx2
#include "engine/element/kernel_isa.inc"
