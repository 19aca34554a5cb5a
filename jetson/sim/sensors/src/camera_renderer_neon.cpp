// The renderer on AArch64: no exposure kernels of its own. The simulator runs on the
// workstation; built for the Jetson (its tests, the lane detector's against rendered frames), it
// exposes one pixel at a time.

#include "camera_renderer_kernels.hpp"

namespace cyclops::sim::expose {

const Kernels* VectorKernels(VectorWidth /*width*/) {
  return nullptr;
}

}  // namespace cyclops::sim::expose
