// The dense-block LU's numerical part for AVX2 with FMA (see block_lu_kernels.hpp).
#define ANCFDAE_BLOCK_LU_NAMESPACE avx2
#define Eigen ancf_eigen_avx2
#include "engine/linalg/block_lu_isa.inc"
