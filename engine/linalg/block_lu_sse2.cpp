// The dense-block LU's numerical part for the x86-64 baseline, SSE2 (see block_lu_kernels.hpp).
#define ANCFDAE_BLOCK_LU_NAMESPACE sse2
#define Eigen ancf_eigen_sse2
#include "engine/linalg/block_lu_isa.inc"
