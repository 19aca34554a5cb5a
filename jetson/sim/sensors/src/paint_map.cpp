#include "cyclops/sim/paint_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cyclops::sim {

PaintMap::PaintMap(const Track& track, double texel_m)
    : track_(track), texel_m_(texel_m), inv_texel_(1.0 / texel_m) {
  // The extent: every road's outermost markings, sampled along the road.
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = min_x;
  double max_x = -min_x;
  double max_y = -min_x;
  for (const Road& road : track.roads()) {
    double reach = 0.0;
    for (const Marking& m : road.markings()) {
      reach = std::max(reach, std::fabs(m.offset_m) + m.width_m);
    }
    const auto samples = static_cast<int>(std::ceil(road.length_m() / 0.02));
    for (int k = 0; k <= samples; ++k) {
      const double s = road.length_m() * k / samples;
      for (const double side : {-reach, reach}) {
        const Vec2 p = road.PointAt(s, side);
        min_x = std::min(min_x, p.x_m);
        min_y = std::min(min_y, p.y_m);
        max_x = std::max(max_x, p.x_m);
        max_y = std::max(max_y, p.y_m);
      }
    }
  }
  if (!(min_x <= max_x)) {
    return;  // no roads: bare floor everywhere
  }
  const double tile_m = kTileTexels * texel_m_;
  origin_x_m_ = min_x - tile_m;
  origin_y_m_ = min_y - tile_m;
  tiles_x_ = static_cast<std::int64_t>(std::ceil((max_x - origin_x_m_) / tile_m)) + 1;
  tiles_y_ = static_cast<std::int64_t>(std::ceil((max_y - origin_y_m_) / tile_m)) + 1;
  const auto count = static_cast<std::size_t>(tiles_x_ * tiles_y_);
  state_.assign(count, TileState::kUnknown);
  tiles_.resize(count);
}

bool PaintMap::MayBePainted(std::int64_t tx, std::int64_t ty) const {
  const double tile_m = kTileTexels * texel_m_;
  const Vec2 centre{origin_x_m_ + (static_cast<double>(tx) + 0.5) * tile_m,
                    origin_y_m_ + (static_cast<double>(ty) + 0.5) * tile_m};
  // Bare within half the tile's diagonal (and half a texel more, for the anti-aliasing
  // footprint of the texels at its corners): bare throughout.
  const double reach = tile_m * std::numbers::sqrt2 * 0.5 + 0.5 * texel_m_;
  return track_.PaintAround(centre, texel_m_).bare_within_m <= reach;
}

const PaintMap::Tile* PaintMap::TileAt(std::int64_t tx, std::int64_t ty) const {
  if (tx < 0 || ty < 0 || tx >= tiles_x_ || ty >= tiles_y_) {
    return nullptr;
  }
  const auto index = static_cast<std::size_t>(ty * tiles_x_ + tx);
  if (state_[index] == TileState::kUnknown) {
    state_[index] = TileState::kBare;
    if (MayBePainted(tx, ty)) {
      auto tile = std::make_unique<Tile>(kTileTexels * kTileTexels);
      bool any = false;
      for (int j = 0; j < kTileTexels; ++j) {
        for (int i = 0; i < kTileTexels;) {
          const Vec2 p{origin_x_m_ + (static_cast<double>(tx * kTileTexels + i) + 0.5) * texel_m_,
                       origin_y_m_ + (static_cast<double>(ty * kTileTexels + j) + 0.5) * texel_m_};
          const PaintSample paint = track_.PaintAround(p, texel_m_);
          const auto level = static_cast<std::uint8_t>(std::lround(255.0 * paint.coverage));
          (*tile)[static_cast<std::size_t>(j) * kTileTexels + static_cast<std::size_t>(i)] = level;
          any = any || level != 0;
          // The texels on the row within the bare floor around this one stay 0 (a nanometre
          // short of it, for the rounding in locating the point).
          const double bare_texels =
              std::min((paint.bare_within_m - 1e-9) * inv_texel_, double{kTileTexels});
          i += 1 + (bare_texels > 0.0 ? static_cast<int>(bare_texels) : 0);
        }
      }
      if (any) {
        tiles_[index] = std::move(tile);
        state_[index] = TileState::kRasterised;
        ++tiles_rasterised_;
      }
    }
  }
  return tiles_[index].get();
}

std::uint8_t PaintMap::Texel(std::int64_t ix, std::int64_t iy) const {
  const std::int64_t tx = ix >= 0 ? ix / kTileTexels : -1;
  const std::int64_t ty = iy >= 0 ? iy / kTileTexels : -1;
  const Tile* tile = TileAt(tx, ty);
  if (tile == nullptr) {
    return 0;
  }
  return (*tile)[static_cast<std::size_t>((iy % kTileTexels) * kTileTexels + ix % kTileTexels)];
}

namespace {

// Where a coordinate falls on the grid: the texel below it (floor() by hand: baseline x86-64
// calls libm for std::floor, and this runs per pixel) and the fraction beyond.
struct GridPoint {
  std::int64_t index;
  float fraction;
};

GridPoint OnGrid(double g) {
  auto i = static_cast<std::int64_t>(g);
  i -= static_cast<double>(i) > g ? 1 : 0;
  return {i, static_cast<float>(g - static_cast<double>(i))};
}

}  // namespace

float PaintMap::Sample(double x_m, double y_m) const {
  if (tiles_x_ == 0) {
    return 0.0f;
  }
  // Texel centres sit at half-texel offsets from the origin.
  const GridPoint row = OnGrid((y_m - origin_y_m_) * inv_texel_ - 0.5);
  return SampleOnRow(row.index, row.fraction, x_m);
}

void PaintMap::SampleRow(double y_m, std::span<const double> x_m, std::span<float> out) const {
  if (tiles_x_ == 0) {
    std::fill(out.begin(), out.end(), 0.0f);
    return;
  }
  const GridPoint row = OnGrid((y_m - origin_y_m_) * inv_texel_ - 0.5);
  // Neighbouring points mostly share a tile: it is looked up once for them.
  std::int64_t cached_tx = std::numeric_limits<std::int64_t>::min();
  const Tile* cached = nullptr;
  const std::int64_t iy = row.index;
  const std::int64_t ty = iy >= 0 ? iy / kTileTexels : -1;
  const std::int64_t ly = iy - ty * kTileTexels;
  for (std::size_t i = 0; i < x_m.size() && i < out.size(); ++i) {
    const GridPoint column = OnGrid((x_m[i] - origin_x_m_) * inv_texel_ - 0.5);
    const std::int64_t ix = column.index;
    const std::int64_t tx = ix >= 0 ? ix / kTileTexels : -1;
    const std::int64_t lx = ix - tx * kTileTexels;
    if (!(ix >= 0 && iy >= 0 && lx + 1 < kTileTexels && ly + 1 < kTileTexels)) {
      out[i] = SampleOnRow(iy, row.fraction, x_m[i]);  // across a tile's edge
      continue;
    }
    if (tx != cached_tx) {
      cached_tx = tx;
      cached = TileAt(tx, ty);
    }
    out[i] = cached == nullptr ? 0.0f : Bilinear(*cached, lx, ly, column.fraction, row.fraction);
  }
}

bool PaintMap::BareWithin(double x_min_m, double y_min_m, double x_max_m, double y_max_m) const {
  if (tiles_x_ == 0) {
    return true;
  }
  // The tiles of the texels below and beside each corner, a texel more each way for the
  // rounding in placing a point on the grid.
  const auto tile_of = [&](double m, double origin_m) {
    const std::int64_t i = OnGrid((m - origin_m) * inv_texel_ - 0.5).index;
    return i >= 0 ? i / kTileTexels : -1;
  };
  const std::int64_t tx0 = tile_of(x_min_m - texel_m_, origin_x_m_);
  const std::int64_t tx1 = tile_of(x_max_m + 2.0 * texel_m_, origin_x_m_);
  const std::int64_t ty0 = tile_of(y_min_m - texel_m_, origin_y_m_);
  const std::int64_t ty1 = tile_of(y_max_m + 2.0 * texel_m_, origin_y_m_);
  for (std::int64_t ty = std::max<std::int64_t>(ty0, 0); ty <= std::min(ty1, tiles_y_ - 1); ++ty) {
    for (std::int64_t tx = std::max<std::int64_t>(tx0, 0); tx <= std::min(tx1, tiles_x_ - 1);
         ++tx) {
      if (TileAt(tx, ty) != nullptr) {
        return false;
      }
    }
  }
  return true;
}

float PaintMap::Bilinear(const Tile& tile, std::int64_t lx, std::int64_t ly, float ax, float ay) {
  const std::uint8_t* row = tile.data() + ly * kTileTexels + lx;
  const float t00 = row[0];
  const float t10 = row[1];
  const float t01 = row[kTileTexels];
  const float t11 = row[kTileTexels + 1];
  const float top = t00 + ax * (t10 - t00);
  const float bottom = t01 + ax * (t11 - t01);
  return (top + ay * (bottom - top)) * (1.0f / 255.0f);
}

float PaintMap::SampleOnRow(std::int64_t iy, float ay, double x_m) const {
  const GridPoint column = OnGrid((x_m - origin_x_m_) * inv_texel_ - 0.5);
  const std::int64_t ix = column.index;
  const float ax = column.fraction;
  const std::int64_t tx = ix >= 0 ? ix / kTileTexels : -1;
  const std::int64_t ty = iy >= 0 ? iy / kTileTexels : -1;
  const std::int64_t lx = ix - tx * kTileTexels;
  const std::int64_t ly = iy - ty * kTileTexels;
  if (ix >= 0 && iy >= 0 && lx + 1 < kTileTexels && ly + 1 < kTileTexels) {
    // All four texels in one tile: the common case.
    const Tile* tile = TileAt(tx, ty);
    return tile == nullptr ? 0.0f : Bilinear(*tile, lx, ly, ax, ay);
  }
  // Across a tile's edge (or off the map): texel by texel.
  const float t00 = Texel(ix, iy);
  const float t10 = Texel(ix + 1, iy);
  const float t01 = Texel(ix, iy + 1);
  const float t11 = Texel(ix + 1, iy + 1);
  const float top = t00 + ax * (t10 - t00);
  const float bottom = t01 + ax * (t11 - t01);
  return (top + ay * (bottom - top)) * (1.0f / 255.0f);
}

}  // namespace cyclops::sim
