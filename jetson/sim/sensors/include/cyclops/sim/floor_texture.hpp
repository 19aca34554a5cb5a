#pragma once

// The proving ground's floor as every camera sees it: grey with a mottled texture (two octaves
// of value noise) and the track's white markings, baked into tiles of 8-bit levels on the paint
// map's grid the first time a camera looks at them. A pixel then costs one bilinear lookup in a
// tile instead of three (two octaves and the paint). One floor serves every truck, as on the
// real floor, and is deterministic for its seed. Spans of points are sampled many at a time
// where the CPU family's kernels have vectors for it (floor_texture_x86.cpp; on AArch64, none:
// the simulator runs on the workstation), with results identical to the one-point path.

#include <cmath>
#include <cstdint>
#include <vector>

#include "cyclops/common/cpu_features.hpp"
#include "cyclops/sim/paint_map.hpp"

namespace cyclops::sim {

// The floor's levels (8-bit, at exposure 1).
struct FloorLook {
  double floor_level_dn = 85.0;   // the grey floor
  double mottle = 0.12;           // its texture, relative contrast
  double paint_level_dn = 215.0;  // white markings
};

// How finely a floor is baked. The far level, for points a camera sees from metres away: a
// pixel there covers centimetres of floor, so texels 4 paint texels wide (16 mm) suffice, and
// the fine octave of the mottle, a centimetre across, averages out to its mean, 0.
struct FloorDetail {
  int texel_scale = 1;  // texels per side of the paint map's, per side of this floor's
  bool fine_mottle = true;

  static FloorDetail Far() { return {4, false}; }
};

class FloorTexture {
 public:
  // `seed` draws the mottle: floors of different details with the same seed share its phases.
  FloorTexture(const PaintMap& paint, const FloorLook& look, std::uint64_t seed,
               FloorDetail detail = {});
  FloorTexture(const FloorTexture&) = delete;
  FloorTexture& operator=(const FloorTexture&) = delete;

  const FloorLook& look() const { return look_; }

  // The level at a floor point (metres), bilinear between texel centres.
  float Level(double x_m, double y_m) const {
    return LevelAtTexel(static_cast<float>((x_m - origin_x_m_) * inv_texel_ - 0.5),
                        static_cast<float>((y_m - origin_y_m_) * inv_texel_ - 0.5));
  }

  // The same in texel coordinates (texel centres at integers), for a caller that steps through
  // many points: x_m = origin_x_m() + (gx + 0.5) * texel_m().
  float LevelAtTexel(float gx, float gy) const {
    if (!(std::fabs(gx) < kFarTexels && std::fabs(gy) < kFarTexels)) {
      return LevelOffGrid(gx, gy);  // NaN, or too far for an integer texel index
    }
    // floor() by hand: baseline x86-64 calls libm for it, and this runs per pixel.
    auto ix = static_cast<std::int32_t>(gx);
    auto iy = static_cast<std::int32_t>(gy);
    ix -= static_cast<float>(ix) > gx ? 1 : 0;
    iy -= static_cast<float>(iy) > gy ? 1 : 0;
    const std::int32_t tx = ix >> kTileShift;  // arithmetic: floor division
    const std::int32_t ty = iy >> kTileShift;
    if (tx < 0 || ty < 0 || tx >= tiles_x_ || ty >= tiles_y_) {
      return LevelOffGrid(gx, gy);
    }
    std::int32_t offset = tile_offsets_[TileSlot(tx, ty)];
    if (offset < 0) {
      offset = Bake(tx, ty);
      if (offset < 0) {
        return LevelOffGrid(gx, gy);
      }
    }
    const std::int32_t texel = offset + ((iy & kTileMask) * kStride) + (ix & kTileMask);
    const std::uint8_t* p = arena_.data() + texel;
    const float ax = gx - static_cast<float>(ix);
    const float ay = gy - static_cast<float>(iy);
    const auto t00 = static_cast<float>(p[0]);
    const auto t10 = static_cast<float>(p[1]);
    const auto t01 = static_cast<float>(p[kStride]);
    const auto t11 = static_cast<float>(p[kStride + 1]);
    const float top = t00 + ax * (t10 - t00);
    const float bottom = t01 + ax * (t11 - t01);
    return top + ay * (bottom - top);
  }

  // Levels at the points (gx0 + c * fx[i] - s * fy[i], gy0 + s * fx[i] + c * fy[i]) in texel
  // coordinates, into out[i], for i in [0, n); where fx[i] is NaN (no floor point), out[i] is
  // otherwise[i]. The renderer's rotation of each pixel's floor point into the world.
  void SampleRotated(float gx0, float gy0, float c, float s, const float* fx, const float* fy,
                     const float* otherwise, int n, float* out) const;
  // The widest vectors SampleRotated may use (on CPUs that have them); for tests of the paths.
  void AllowVectors(VectorWidth widest);
  void AllowVectors(bool allow) { AllowVectors(allow ? VectorWidth::k512 : VectorWidth::kNone); }
  VectorWidth vectors() const { return vectors_; }

  double origin_x_m() const { return origin_x_m_; }
  double origin_y_m() const { return origin_y_m_; }
  double texel_m() const { return texel_m_; }
  std::size_t tiles_baked() const { return tiles_baked_; }

  // A tile's texel columns in the mottle's tables (for Bake and its kernels).
  struct MottleColumns;

  // The tiled layout, for the vectorised sampler.
  static constexpr int kTileShift = 6;
  static constexpr int kTileTexels = 1 << kTileShift;
  static constexpr int kTileMask = kTileTexels - 1;
  // A tile carries its neighbours' first column and row, so that bilinear lookups stay in it.
  static constexpr int kStride = kTileTexels + 1;
  static constexpr int kTileBytes = kStride * kStride;
  static constexpr float kFarTexels = 1e9f;

 private:
  // Tile (tx, ty)'s place in tile_offsets_, for -1 <= tx <= tiles_x_ and -1 <= ty <= tiles_y_.
  std::size_t TileSlot(std::int32_t tx, std::int32_t ty) const {
    return (static_cast<std::size_t>(ty + 1) << slot_row_shift_) + static_cast<std::size_t>(tx + 1);
  }
  // The exact level at a floor point, from the noise tables and the paint map; in two steps
  // for baking, the mottle's row and a point on it with its paint.
  float Shade(double x_m, double y_m) const;
  struct MottleRow;
  MottleRow MottleAt(double y_m) const;
  float Shade(const MottleRow& row, double x_m, float paint) const;
  float Shade(const MottleRow& row, const MottleColumns& columns, std::size_t i, float paint) const;
  float LevelOffGrid(float gx, float gy) const;
  // Bakes a tile into the arena and returns its offset there.
  std::int32_t Bake(std::int32_t tx, std::int32_t ty) const;
  // SampleRotated point by point.
  void SampleOne(float gx0, float gy0, float c, float s, const float* fx, const float* fy,
                 const float* otherwise, int n, float* out) const;
  // The kernels: what they do (Kernels, floor_texture_kernels.hpp) and the CPU family's
  // (Vectors, in its file), nested so that they reach the tiles. VectorKernels gives the
  // family's of the widest width up to `width` that the CPU runs, or nullptr.
  struct Kernels;
  struct Vectors;
  static const Kernels* VectorKernels(VectorWidth width);

  const PaintMap& paint_;
  FloorLook look_;
  FloorDetail detail_;
  double texel_m_;
  double inv_texel_;
  double origin_x_m_ = 0.0;
  double origin_y_m_ = 0.0;
  std::int32_t tiles_x_ = 0;
  std::int32_t tiles_y_ = 0;
  std::vector<float> mottle_fine_;
  std::vector<float> mottle_coarse_;
  // Each tile's offset in the arena, -1 until it is baked. Offsets, not pointers, so that the
  // arena may grow, and so that eight can be gathered at once. The grid has a border of tiles
  // that are never baked, so that the vector path clamps a point's tile into it instead of
  // testing it against the grid's bounds, and rows of a power of two, so that it shifts instead
  // of multiplying.
  mutable std::vector<std::int32_t> tile_offsets_;
  int slot_row_shift_ = 1;
  mutable std::vector<std::uint8_t> arena_;
  mutable std::size_t tiles_baked_ = 0;
  VectorWidth vectors_ = VectorWidth::kNone;
  const Kernels* kernels_ = nullptr;  // nullptr: one point at a time
};

}  // namespace cyclops::sim
