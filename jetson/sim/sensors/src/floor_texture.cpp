#include "cyclops/sim/floor_texture.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "floor_texture_kernels.hpp"

namespace cyclops::sim {
namespace {

using mottle::kMottleSize;
using mottle::Periodic;

constexpr double kMottleFineM = 0.01;
constexpr double kMottleCoarseM = 0.08;
// Floor beyond the painted extent that is baked too: what a camera sees of the floor around a
// truck that has left the track. Farther out, levels are computed point by point.
constexpr double kMarginM = 3.0;
// Bytes after the last tile, so that a 4-byte gather at its last texel stays in the arena.
constexpr std::size_t kArenaPad = 4;
// The most address space a floor reserves for its arena up front (it grows beyond if need be).
constexpr std::size_t kArenaReserveCap = std::size_t{512} << 20;

std::vector<float> ValueNoise(std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(static_cast<std::size_t>(kMottleSize) * kMottleSize);
  for (float& x : v) {
    x = u(rng);
  }
  return v;
}

// The floor's level where the mottle's octaves read these columns, under this much paint.
float ShadeAt(const FloorLook& look, bool fine_mottle, const Periodic& fine_row,
              const Periodic& coarse_row, const Periodic::Column& fine_column,
              const Periodic::Column& coarse_column, float paint) {
  const float fine = fine_mottle ? 0.6f * fine_row.At(fine_column) : 0.0f;
  const float mottle = fine + 0.4f * coarse_row.At(coarse_column);
  const float floor =
      static_cast<float>(look.floor_level_dn) * (1.0f + static_cast<float>(look.mottle) * mottle);
  return floor + paint * (static_cast<float>(look.paint_level_dn) - floor);
}

}  // namespace

FloorTexture::FloorTexture(const PaintMap& paint, const FloorLook& look, std::uint64_t seed,
                           FloorDetail detail)
    : paint_(paint),
      look_(look),
      detail_(detail),
      texel_m_(paint.texel_m() * std::max(detail.texel_scale, 1)),
      inv_texel_(1.0 / texel_m_) {
  AllowVectors(VectorWidth::k512);
  std::mt19937_64 rng(seed ^ 0xC0FFEEull);
  mottle_fine_ = ValueNoise(rng);
  mottle_coarse_ = ValueNoise(rng);
  // On the paint map's texel grid, so that at full detail baking reads its texels without
  // interpolating. With no roads, no tiles: every level is computed where it is asked for.
  if (paint.width_m() > 0.0 && paint.height_m() > 0.0) {
    const double margin_texels = std::ceil(kMarginM * inv_texel_);
    origin_x_m_ = paint.origin_x_m() - margin_texels * texel_m_;
    origin_y_m_ = paint.origin_y_m() - margin_texels * texel_m_;
    const double tile_m = kTileTexels * texel_m_;
    tiles_x_ =
        static_cast<std::int32_t>(std::ceil((paint.width_m() + 2.0 * kMarginM) / tile_m)) + 1;
    tiles_y_ =
        static_cast<std::int32_t>(std::ceil((paint.height_m() + 2.0 * kMarginM) / tile_m)) + 1;
  }
  while ((1 << slot_row_shift_) < tiles_x_ + 2) {
    ++slot_row_shift_;
  }
  tile_offsets_.assign(static_cast<std::size_t>(tiles_y_ + 2) << slot_row_shift_, -1);
  // Room for every tile of the grid, up to a cap: address space, whose pages are touched only
  // as tiles are baked. A run then pays no copies and no second page faults for the arena's
  // growth (2-3% of paper Scenario 1's time when it grew by doubling).
  const std::size_t grid_bytes =
      static_cast<std::size_t>(tiles_x_) * static_cast<std::size_t>(tiles_y_) * kTileBytes;
  arena_.reserve(std::min(grid_bytes, kArenaReserveCap) + kArenaPad);
}

void FloorTexture::AllowVectors(VectorWidth widest) {
  vectors_ = AtMostCpus(widest);
  kernels_ = VectorKernels(vectors_);
}

FloorTexture::MottleRow FloorTexture::MottleAt(double y_m) const {
  const auto yf = static_cast<float>(y_m);
  return {Periodic(mottle_fine_, yf, static_cast<float>(1.0 / kMottleFineM)),
          Periodic(mottle_coarse_, yf, static_cast<float>(1.0 / kMottleCoarseM))};
}

float FloorTexture::Shade(const MottleRow& row, double x_m, float paint) const {
  const auto xf = static_cast<float>(x_m);
  return ShadeAt(look_, detail_.fine_mottle, row.fine, row.coarse,
                 Periodic::ColumnOf(xf, row.fine.inv_scale()),
                 Periodic::ColumnOf(xf, row.coarse.inv_scale()), paint);
}

float FloorTexture::Shade(const MottleRow& row, const MottleColumns& columns, std::size_t i,
                          float paint) const {
  return ShadeAt(look_, detail_.fine_mottle, row.fine, row.coarse, columns.fine.At(i),
                 columns.coarse.At(i), paint);
}

float FloorTexture::Shade(double x_m, double y_m) const {
  return Shade(MottleAt(y_m), x_m, paint_.Sample(x_m, y_m));
}

float FloorTexture::LevelOffGrid(float gx, float gy) const {
  return Shade(origin_x_m_ + (static_cast<double>(gx) + 0.5) * texel_m_,
               origin_y_m_ + (static_cast<double>(gy) + 0.5) * texel_m_);
}

std::int32_t FloorTexture::Bake(std::int32_t tx, std::int32_t ty) const {
  const std::size_t offset = tiles_baked_ * static_cast<std::size_t>(kTileBytes);
  if (offset + kTileBytes > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    return -1;  // the arena is full (some 8,000 square metres at 4 mm): shade point by point
  }
  arena_.resize(offset + kTileBytes + kArenaPad);
  std::uint8_t* tile = arena_.data() + offset;
  std::array<double, kStride> x{};
  for (int i = 0; i < kStride; ++i) {
    x[static_cast<std::size_t>(i)] =
        origin_x_m_ + (static_cast<double>(tx * kTileTexels + i) + 0.5) * texel_m_;
  }
  std::array<float, kStride> paint{};
  // The mottle's columns are the same on every row of the tile: found once.
  MottleColumns columns{};
  const MottleRow first = MottleAt(origin_y_m_);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto xf = static_cast<float>(x[i]);
    columns.fine.Set(i, Periodic::ColumnOf(xf, first.fine.inv_scale()));
    columns.coarse.Set(i, Periodic::ColumnOf(xf, first.coarse.inv_scale()));
  }
  // Most tiles a camera sees lie beside the track, far from any paint: their rows are not
  // sampled, paint being 0 throughout.
  const double y_first = origin_y_m_ + (static_cast<double>(ty * kTileTexels) + 0.5) * texel_m_;
  const double y_last = y_first + static_cast<double>(kStride - 1) * texel_m_;
  const bool bare = paint_.BareWithin(x.front(), y_first, x.back(), y_last);
  for (int j = 0; j < kStride; ++j) {
    const double y = origin_y_m_ + (static_cast<double>(ty * kTileTexels + j) + 0.5) * texel_m_;
    const MottleRow mottle = MottleAt(y);
    if (!bare) {
      paint_.SampleRow(y, x, paint);
    }
    std::uint8_t* row = tile + (static_cast<std::size_t>(j) * kStride);
    const std::size_t done =
        kernels_ == nullptr ? 0 : kernels_->shade_row(*this, mottle, columns, paint.data(), row);
    for (std::size_t i = done; i < x.size(); ++i) {
      // Rounded: non-negative after the clamp, so a half added and truncated.
      const float level = std::clamp(Shade(mottle, columns, i, paint[i]), 0.0f, 255.0f) + 0.5f;
      row[i] = static_cast<std::uint8_t>(level);  // NOLINT(*-incorrect-roundings)
    }
  }
  const auto at = static_cast<std::int32_t>(offset);
  tile_offsets_[TileSlot(tx, ty)] = at;
  ++tiles_baked_;
  return at;
}

void FloorTexture::SampleOne(float gx0, float gy0, float c, float s, const float* fx,
                             const float* fy, const float* otherwise, int n, float* out) const {
  for (int i = 0; i < n; ++i) {
    out[i] = std::isnan(fx[i])
                 ? otherwise[i]
                 : LevelAtTexel(gx0 + c * fx[i] - s * fy[i], gy0 + s * fx[i] + c * fy[i]);
  }
}

void FloorTexture::SampleRotated(float gx0, float gy0, float c, float s, const float* fx,
                                 const float* fy, const float* otherwise, int n, float* out) const {
  if (kernels_ != nullptr) {
    kernels_->sample_rotated(*this, gx0, gy0, c, s, fx, fy, otherwise, n, out);
  } else {
    SampleOne(gx0, gy0, c, s, fx, fy, otherwise, n, out);
  }
}

}  // namespace cyclops::sim
