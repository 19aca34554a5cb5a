// Camera health's sums built for AVX2 and for AVX-512 (in 512-bit vectors), the CPU's widest
// picked at run time.

#include "camera_health_kernels.hpp"
#include "cyclops/common/simd_x86.hpp"

namespace cyclops::perception::health {
namespace {

namespace avx2 {
#define CYCLOPS_LOOPS_TARGET CYCLOPS_AVX2
#include "camera_health_loops.inc"
#undef CYCLOPS_LOOPS_TARGET
constexpr Kernels kKernels{&SumChunk};
}  // namespace avx2

namespace avx512 {
#define CYCLOPS_LOOPS_TARGET CYCLOPS_AVX512
#include "camera_health_loops.inc"
#undef CYCLOPS_LOOPS_TARGET
constexpr Kernels kKernels{&SumChunk};
}  // namespace avx512

}  // namespace

const Kernels* VectorKernels(VectorWidth width) {
  return X86Kernels<Kernels>(width, &avx512::kKernels, &avx2::kKernels);
}

}  // namespace cyclops::perception::health
