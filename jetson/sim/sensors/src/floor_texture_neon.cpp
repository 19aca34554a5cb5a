// The floor on AArch64: no kernels of its own. The simulator runs on the workstation; built
// for the Jetson (its tests, the lane detector's against rendered frames), it samples one point
// at a time.

#include "floor_texture_kernels.hpp"

namespace cyclops::sim {

const FloorTexture::Kernels* FloorTexture::VectorKernels(VectorWidth /*width*/) {
  return nullptr;
}

}  // namespace cyclops::sim
