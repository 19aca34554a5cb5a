// The binariser's loops built for AVX2 and for AVX-512 (in 512-bit vectors), the CPU's widest
// picked at run time: what were the loops' target clones.

#include <cstddef>
#include <cstdint>

#include "cyclops/common/simd_x86.hpp"
#include "view_binariser_kernels.hpp"

namespace cyclops::perception::binarise {
namespace {

namespace avx2 {
#define CYCLOPS_LOOPS_TARGET CYCLOPS_AVX2
#include "view_binariser_loops.inc"
#undef CYCLOPS_LOOPS_TARGET
constexpr Kernels kKernels{&AcrossFive,  &AcrossThree, &DownFive,           &DownThree,
                           &Differences, &AddRow,      &MoveDownAndCompare, &AboveLevel};
}  // namespace avx2

namespace avx512 {
#define CYCLOPS_LOOPS_TARGET CYCLOPS_AVX512
#include "view_binariser_loops.inc"
#undef CYCLOPS_LOOPS_TARGET
constexpr Kernels kKernels{&AcrossFive,  &AcrossThree, &DownFive,           &DownThree,
                           &Differences, &AddRow,      &MoveDownAndCompare, &AboveLevel};
}  // namespace avx512

}  // namespace

const Kernels* VectorKernels(VectorWidth width) {
  return X86Kernels<Kernels>(width, &avx512::kKernels, &avx2::kKernels);
}

}  // namespace cyclops::perception::binarise
