#pragma once

// BilinearRemap's kernels: the portable one in bilinear_remap.cpp, the CPU family's in
// bilinear_remap_x86.cpp or bilinear_remap_neon.cpp. Each gives cv::remap's bits.

#include <cstddef>
#include <cstdint>

#include "cyclops/common/cpu_features.hpp"

namespace cyclops::perception::remap {

constexpr int kFractionBits = 5;  // cv::remap's INTER_BITS
constexpr int kFractions = 1 << kFractionBits;
constexpr int kWeightBits = 2 * kFractionBits;

// A window: 16 view pixels whose reads all lie in 64 bytes of three frame rows (see
// BilinearRemap::FindWindows).
constexpr std::size_t kWindowPixels = 16;
constexpr std::size_t kWindowBytes = 64;

// What a kernel reads for view pixels [0, n), none of them an edge pixel (BilinearRemap
// redoes those): each one's top-left read as an index into the frame, the pixel below it a
// frame row on, and its fraction 32 fy + fx.
struct Run {
  const std::uint8_t* frame;
  std::ptrdiff_t frame_width_px;
  const std::int32_t* offsets;
  const std::uint16_t* fracs;
  std::size_t n;
  // Where the kernels read windows: per 16 pixels, the window's first byte in the frame (-1
  // where their reads fit none), and per pixel k the byte of its top-left read in the window's
  // first two rows (64 * row + column), at bytes 4k and 4k + 2 of the 16's 64 (the second,
  // the right-hand read).
  const std::int32_t* window_bases;
  const std::uint8_t* window_reads;
};

struct Kernels {
  // Writes view[0, k) for some k <= run.n and returns k: the portable kernel does the rest.
  std::size_t (*blend)(const Run& run, std::uint8_t* view);
  // Whether `blend` reads the windows, which BilinearRemap then finds for it.
  bool reads_windows;
};

// The family's kernels of the widest width up to `width` that it has and the CPU runs, or
// nullptr where there are none (always for kNone).
const Kernels* VectorKernels(VectorWidth width);

// One pixel, as cv::remap computes it: the reads weighted by (32 - fx, fx) and (32 - fy, fy),
// the sum rounded to nearest.
inline std::uint8_t Blend(int top_left, int top_right, int bottom_left, int bottom_right,
                          unsigned frac) {
  const int fy = static_cast<int>(frac >> kFractionBits);
  const int fx = static_cast<int>(frac & (kFractions - 1));
  const int sum = (top_left * (kFractions - fx) + top_right * fx) * (kFractions - fy) +
                  (bottom_left * (kFractions - fx) + bottom_right * fx) * fy;
  return static_cast<std::uint8_t>((sum + (1 << (kWeightBits - 1))) >> kWeightBits);
}

}  // namespace cyclops::perception::remap
