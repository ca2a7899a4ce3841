// The element kernel for the build machine (-DANCFDAE_NATIVE=ON) (see kernel.hpp): its own
// namespace, and Eigen under its own name.
#define ANCFDAE_KERNEL_NAMESPACE native
#define Eigen ancf_eigen_native
#include "engine/element/kernel_isa.inc"
