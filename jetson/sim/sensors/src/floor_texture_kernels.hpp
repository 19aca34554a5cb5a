#pragma once

// FloorTexture's kernels: what the portable code in floor_texture.cpp and the CPU family's in
// floor_texture_x86.cpp or floor_texture_neon.cpp share.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cyclops/sim/floor_texture.hpp"

namespace cyclops::sim {
namespace mottle {

constexpr int kMottleSize = 256;  // texels per side of each periodic octave

// floor() by hand where an int32 holds it: baseline x86-64 calls libm for std::floor.
inline float Floor(float g) {
  if (!(std::fabs(g) < 2.0e9f)) {
    return std::floor(g);  // a floor point some 20,000 km out, or NaN
  }
  const auto i = static_cast<float>(static_cast<std::int32_t>(g));
  return i > g ? i - 1.0f : i;
}

// Bilinear, periodic lookup in a kMottleSize^2 table at `scale_m` per texel. Floats suffice:
// the texture's phase only has to be continuous, not exact. In two steps, a row of the floor
// and a point on it, so that baking a row of texels finds the table's rows once.
class Periodic {
 public:
  Periodic(const std::vector<float>& table, float y_m, float inv_scale) : inv_scale_(inv_scale) {
    const float gy = y_m * inv_scale;
    const float fy = Floor(gy);
    ay_ = gy - fy;
    const auto iy = static_cast<std::int32_t>(fy);
    row0_ = table.data() + (static_cast<std::size_t>(iy & kMask) * kMottleSize);
    row1_ = table.data() + (static_cast<std::size_t>((iy + 1) & kMask) * kMottleSize);
  }

  // Where a point falls in the table's columns: the two it lies between and the fraction.
  struct Column {
    std::uint32_t i0;
    std::uint32_t i1;
    float ax;
  };
  static Column ColumnOf(float x_m, float inv_scale) {
    const float gx = x_m * inv_scale;
    const float fx = Floor(gx);
    const auto ix = static_cast<std::int32_t>(fx);
    return {static_cast<std::uint32_t>(ix & kMask), static_cast<std::uint32_t>((ix + 1) & kMask),
            gx - fx};
  }

  float At(float x_m) const { return At(ColumnOf(x_m, inv_scale_)); }
  float At(const Column& c) const {
    const float top = row0_[c.i0] + c.ax * (row0_[c.i1] - row0_[c.i0]);
    const float bottom = row1_[c.i0] + c.ax * (row1_[c.i1] - row1_[c.i0]);
    return top + ay_ * (bottom - top);
  }
  float inv_scale() const { return inv_scale_; }
  // The row's two table rows and the fraction between them, for the vector path.
  const float* row0() const { return row0_; }
  const float* row1() const { return row1_; }
  float ay() const { return ay_; }

 private:
  static constexpr std::int32_t kMask = kMottleSize - 1;
  float inv_scale_;
  float ay_ = 0.0f;
  const float* row0_ = nullptr;
  const float* row1_ = nullptr;
};

}  // namespace mottle

// The mottle's octaves along one row of the floor.
struct FloorTexture::MottleRow {
  mottle::Periodic fine;
  mottle::Periodic coarse;
};

// A tile's texel columns in the mottle's tables: the same on each of its rows. Each field an
// array of its own, for the vector path's gathers.
struct FloorTexture::MottleColumns {
  struct Octave {
    std::array<std::int32_t, kStride> i0;
    std::array<std::int32_t, kStride> i1;
    std::array<float, kStride> ax;
    void Set(std::size_t i, const mottle::Periodic::Column& c) {
      i0[i] = static_cast<std::int32_t>(c.i0);
      i1[i] = static_cast<std::int32_t>(c.i1);
      ax[i] = c.ax;
    }
    mottle::Periodic::Column At(std::size_t i) const {
      return {static_cast<std::uint32_t>(i0[i]), static_cast<std::uint32_t>(i1[i]), ax[i]};
    }
  };
  Octave fine;
  Octave coarse;
};

struct FloorTexture::Kernels {
  // Bake's levels of a row of texels [0, k), for some k <= kStride, returning k: the portable
  // loop shades the rest.
  std::size_t (*shade_row)(const FloorTexture& texture, const MottleRow& mottle,
                           const MottleColumns& columns, const float* paint, std::uint8_t* out);
  // SampleRotated, all of it (the kernels take the one-point path where they must).
  void (*sample_rotated)(const FloorTexture& texture, float gx0, float gy0, float c, float s,
                         const float* fx, const float* fy, const float* otherwise, int n,
                         float* out);
};

}  // namespace cyclops::sim
