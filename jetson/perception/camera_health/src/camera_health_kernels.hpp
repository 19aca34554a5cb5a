#pragma once

// Camera health's kernels: one loop (camera_health_loops.inc), built for the build's baseline
// in camera_health.cpp and for the CPU family's wider vectors in camera_health_x86.cpp (AArch64's
// baseline has 128-bit vectors and no wider ones: camera_health_neon.cpp has none of its own).

#include <cstddef>
#include <cstdint>

#include "cyclops/common/cpu_features.hpp"

namespace cyclops::perception::health {

// Sums over samples [0, n): n is at most kChunk, so that 32 bits hold the squares' sum.
constexpr std::size_t kChunk = 65536;
struct ChunkSums {
  std::uint32_t sum = 0;
  std::uint32_t sum_sq = 0;
  std::uint32_t saturated = 0;
  std::uint32_t abs_diff = 0;
};

struct Kernels {
  ChunkSums (*sum_chunk)(const std::uint8_t* samples, const std::uint8_t* previous, std::size_t n,
                         std::uint32_t level);
};

// The family's kernels of the widest width up to `width` that it has and the CPU runs, or
// nullptr where there are none (always for kNone).
const Kernels* VectorKernels(VectorWidth width);

}  // namespace cyclops::perception::health
