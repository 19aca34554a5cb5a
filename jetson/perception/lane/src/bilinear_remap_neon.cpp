// BilinearRemap's AArch64 kernel, eight pixels at a time. NEON has no gather: each pixel's two
// pairs of reads are 16-bit lane loads, and what vectors buy is the weights' arithmetic, done
// in 16-bit lanes and widened only for the last multiply (the sum reaches 255 * 1024).

#include <arm_neon.h>

#include <cstring>
#include <utility>

#include "bilinear_remap_kernels.hpp"

namespace cyclops::perception::remap {
namespace {

inline std::uint16_t PairAt(const std::uint8_t* p) {
  std::uint16_t pair = 0;
  std::memcpy(&pair, p, sizeof pair);
  return pair;
}

// The two bytes at p[offsets[k]] and the one after, into lane k (little-endian: the left-hand
// read in the low byte).
template <int... kLanes>
inline uint16x8_t LoadPairs(const std::uint8_t* p, const std::int32_t* offsets,
                            std::integer_sequence<int, kLanes...> /*lanes*/) {
  uint16x8_t pairs = vdupq_n_u16(0);
  ((pairs = vsetq_lane_u16(PairAt(p + offsets[kLanes]), pairs, kLanes)), ...);
  return pairs;
}

inline uint16x8_t LoadPairs(const std::uint8_t* p, const std::int32_t* offsets) {
  return LoadPairs(p, offsets, std::make_integer_sequence<int, 8>());
}

// A row's two reads, weighted (32 - fx) and fx: at most 255 * 32, which 16 bits hold.
inline uint16x8_t AlongRow(uint16x8_t pairs, uint16x8_t fx, uint16x8_t rest_x) {
  const uint16x8_t left = vandq_u16(pairs, vdupq_n_u16(0xFF));
  const uint16x8_t right = vshrq_n_u16(pairs, 8);
  return vmlaq_u16(vmulq_u16(left, rest_x), right, fx);
}

std::size_t BlendNeon(const Run& run, std::uint8_t* view) {
  const std::uint8_t* frame = run.frame;
  const std::uint8_t* below = run.frame + run.frame_width_px;
  const uint16x8_t low_bits = vdupq_n_u16(kFractions - 1);
  const uint16x8_t whole = vdupq_n_u16(kFractions);
  std::size_t i = 0;
  for (; i + 8 <= run.n; i += 8) {
    const uint16x8_t frac = vld1q_u16(run.fracs + i);
    const uint16x8_t fx = vandq_u16(frac, low_bits);
    const uint16x8_t fy = vshrq_n_u16(frac, kFractionBits);
    const uint16x8_t rest_x = vsubq_u16(whole, fx);
    const uint16x8_t rest_y = vsubq_u16(whole, fy);
    const uint16x8_t top = AlongRow(LoadPairs(frame, run.offsets + i), fx, rest_x);
    const uint16x8_t bottom = AlongRow(LoadPairs(below, run.offsets + i), fx, rest_x);
    const uint32x4_t low = vmlal_u16(vmull_u16(vget_low_u16(top), vget_low_u16(rest_y)),
                                     vget_low_u16(bottom), vget_low_u16(fy));
    const uint32x4_t high = vmlal_high_u16(vmull_high_u16(top, rest_y), bottom, fy);
    // Shifted right with rounding: (sum + 512) >> 10, as Blend rounds; at most 255.
    const uint16x8_t words =
        vcombine_u16(vrshrn_n_u32(low, kWeightBits), vrshrn_n_u32(high, kWeightBits));
    vst1_u8(view + i, vmovn_u16(words));
  }
  return i;
}

constexpr Kernels kNeon{&BlendNeon, false};

}  // namespace

const Kernels* VectorKernels(VectorWidth width) {
  return AtMostCpus(width) == VectorWidth::k128 ? &kNeon : nullptr;
}

}  // namespace cyclops::perception::remap
