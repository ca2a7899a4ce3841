// The dense-block LU's numerical part for the build machine (-DANCFDAE_NATIVE=ON) (see block_lu_kernels.hpp).
#define ANCFDAE_BLOCK_LU_NAMESPACE native
#define Eigen ancf_eigen_native
#include "engine/linalg/block_lu_isa.inc"
