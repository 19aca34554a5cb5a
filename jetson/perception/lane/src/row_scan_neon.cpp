// The row sums' AArch64 kernel: sixteen bytes at a time, as two vectors of eight 16-bit sums.

#include <arm_neon.h>

#include "row_scan.hpp"

namespace cyclops::perception::row_scan {
namespace {

// The running sums of eight 16-bit lanes, not counting what came before them: each step adds
// the vector moved up by 1, 2, then 4 lanes (zeros coming in).
inline uint16x8_t SumWithin(uint16x8_t x) {
  const uint16x8_t zero = vdupq_n_u16(0);
  x = vaddq_u16(x, vextq_u16(zero, x, 7));
  x = vaddq_u16(x, vextq_u16(zero, x, 6));
  return vaddq_u16(x, vextq_u16(zero, x, 4));
}

std::size_t RunningSumsNeon(const std::uint8_t* in, std::size_t n, std::uint16_t* out) {
  uint16x8_t carry = vdupq_n_u16(0);
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16) {
    const uint8x16_t bytes = vld1q_u8(in + i);
    const uint16x8_t low = vaddq_u16(SumWithin(vmovl_u8(vget_low_u8(bytes))), carry);
    const uint16x8_t high = vaddq_u16(SumWithin(vmovl_high_u8(bytes)), vdupq_laneq_u16(low, 7));
    vst1q_u16(out + i, low);
    vst1q_u16(out + i + 8, high);
    carry = vdupq_laneq_u16(high, 7);
  }
  return i;
}

constexpr Kernels kNeon{&RunningSumsNeon};

}  // namespace

const Kernels* VectorKernels(VectorWidth width) {
  return AtMostCpus(width) == VectorWidth::k128 ? &kNeon : nullptr;
}

}  // namespace cyclops::perception::row_scan
