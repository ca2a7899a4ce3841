// The element kernel for AVX-512 (F, DQ, VL, BW) (see kernel.hpp): its own namespace, and Eigen
// under its own name.
#define ANCFDAE_KERNEL_NAMESPACE avx512
#define Eigen ancf_eigen_avx512
#include "engine/element/kernel_isa.inc"
