#pragma once

// CameraRenderer's exposure kernels: the portable one-pixel step in camera_renderer.cpp's
// terms, and the CPU family's in camera_renderer_x86.cpp or camera_renderer_neon.cpp.

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "cyclops/common/cpu_features.hpp"

namespace cyclops::sim::expose {

// Small enough to stay in cache; a frame reads it from a random start. The table carries the
// first kNoiseWrap samples again after the last, so that a vector of them (sixteen floats at the
// widest) is one load wherever it starts.
constexpr std::size_t kNoiseSamples = 1 << 16;
constexpr std::size_t kNoiseWrap = 16;

// A level that marks a pixel outside the lens's image circle, drawn black.
constexpr float kOutsideLens = -1.0f;

// Pixel i's noise is sample (start + i) of the run: the same whatever else is drawn. The table
// is readable kNoiseWrap samples past any start, so that a vector of them is one load.
struct NoiseWalk {
  const float* samples;
  std::size_t start;
  const float* At(std::size_t pixel) const {
    return samples + ((start + pixel) & (kNoiseSamples - 1));
  }
};

// Levels exposed into 8-bit pixels: level * gain + noise, clamped and rounded.
inline void ExposeOne(float level, float gain, float noise, std::uint8_t* out) {
  if (level == kOutsideLens) {
    *out = 0;
    return;
  }
  // Non-negative after the clamp, so adding a half and truncating rounds, without the libm call
  // that lround is per pixel.
  const float clipped = std::clamp(level * gain + noise, 0.0f, 255.0f) + 0.5f;
  *out = static_cast<std::uint8_t>(clipped);  // NOLINT(bugprone-incorrect-roundings)
}

struct Kernels {
  // ExposeOne for pixels [0, n) of a run, pixel i's noise sample (pixel + i) of the walk.
  void (*run)(const float* level, const float* gain, const NoiseWalk& noise, std::size_t pixel,
              int n, std::uint8_t* out);
  // The same for n pixels of a row that are not side by side: `column` holds theirs, and the
  // noise is each one's own sample (row_pixel + column). Returns how many, from the first, it
  // exposed: the portable step does the rest.
  int (*scattered)(const float* level, const float* gain, const NoiseWalk& noise,
                   std::size_t row_pixel, const std::uint16_t* column, int n, std::uint8_t* row);
};

// The family's kernels of the widest width up to `width` that it has and the CPU runs, or
// nullptr where there are none (always for kNone).
const Kernels* VectorKernels(VectorWidth width);

}  // namespace cyclops::sim::expose
