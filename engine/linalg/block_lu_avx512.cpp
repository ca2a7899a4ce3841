// The dense-block LU's numerical part for AVX-512 (see block_lu_kernels.hpp).
#define ANCFDAE_BLOCK_LU_NAMESPACE avx512
#define Eigen ancf_eigen_avx512
#include "engine/linalg/block_lu_isa.inc"
