// Camera health on AArch64: NEON is the baseline there, so the portable loop, built at -O3, is
// already vectorised in 128-bit vectors; there are none wider to build it for.

#include "camera_health_kernels.hpp"

namespace cyclops::perception::health {

const Kernels* VectorKernels(VectorWidth /*width*/) {
  return nullptr;
}

}  // namespace cyclops::perception::health
