#include "cpu_family.hpp"
#include "cyclops/common/simd_x86.hpp"

namespace cyclops {

bool CpuHasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

bool CpuHasAvx512() {
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                          __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
  return has;
}

bool CpuHasAvx512Vbmi() {
  static const bool has = CpuHasAvx512() && __builtin_cpu_supports("avx512vbmi");
  return has;
}

namespace cpu_family {

// No kernels of 128 bits: SSE2 is x86-64's baseline, which the portable loops are built for.
const char* KernelName(VectorWidth width) {
  switch (width) {
    case VectorWidth::k256:
      return "AVX2";
    case VectorWidth::k512:
      return "AVX-512";
    case VectorWidth::kNone:
    case VectorWidth::k128:
      break;
  }
  return nullptr;
}

bool CpuHas(VectorWidth width) {
  switch (width) {
    case VectorWidth::k256:
      return CpuHasAvx2();
    case VectorWidth::k512:
      // The AVX-512 kernels finish their tails with AVX2 ones.
      return CpuHasAvx512() && CpuHasAvx2();
    case VectorWidth::kNone:
    case VectorWidth::k128:
      break;
  }
  return false;
}

}  // namespace cpu_family
}  // namespace cyclops
