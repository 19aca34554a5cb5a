#pragma once

// The track's painted markings rasterised for the camera renderer: paint coverage on a fine
// floor grid, built tile by tile when a camera first looks at a tile, so a run pays only for
// the floor it sees. Tiles far from every marking are recognised as bare without rasterising.
// One map serves every truck on the track.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cyclops/sim/track.hpp"

namespace cyclops::sim {

class PaintMap {
 public:
  // `texel_m`: grid spacing. 4 mm is the lane detector's bird's-eye resolution (250 px/m) and
  // keeps a 2 cm line five texels wide with anti-aliased edges; finer costs four times the
  // memory and baking for every halving, and the camera's far field cannot use it.
  explicit PaintMap(const Track& track, double texel_m = 0.004);
  PaintMap(const PaintMap&) = delete;
  PaintMap& operator=(const PaintMap&) = delete;

  // Paint coverage (0 bare floor, 1 paint) at a floor point, bilinear between texel centres.
  float Sample(double x_m, double y_m) const;
  // Sample at (x_m[i], y_m) into out[i]: the same values, for a row of points.
  void SampleRow(double y_m, std::span<const double> x_m, std::span<float> out) const;
  // Whether Sample is 0 at every point of the rectangle: no texel it would read is painted.
  bool BareWithin(double x_min_m, double y_min_m, double x_max_m, double y_max_m) const;

  double texel_m() const { return texel_m_; }
  // The painted extent's grid: texel (i, j) is centred at origin + (i + 0.5, j + 0.5) texels.
  double origin_x_m() const { return origin_x_m_; }
  double origin_y_m() const { return origin_y_m_; }
  double width_m() const { return static_cast<double>(tiles_x_ * kTileTexels) * texel_m_; }
  double height_m() const { return static_cast<double>(tiles_y_ * kTileTexels) * texel_m_; }
  std::size_t tiles_rasterised() const { return tiles_rasterised_; }

 private:
  static constexpr int kTileTexels = 64;
  using Tile = std::vector<std::uint8_t>;

  // Coverage of one texel, as 0..255.
  std::uint8_t Texel(std::int64_t ix, std::int64_t iy) const;
  const Tile* TileAt(std::int64_t tx, std::int64_t ty) const;
  // Sample on texel row iy, a fraction ay towards the next.
  float SampleOnRow(std::int64_t iy, float ay, double x_m) const;
  // Texel (lx, ly) of a tile and its neighbours to the right and below, interpolated.
  static float Bilinear(const Tile& tile, std::int64_t lx, std::int64_t ly, float ax, float ay);
  bool MayBePainted(std::int64_t tx, std::int64_t ty) const;

  const Track& track_;
  double texel_m_;
  double inv_texel_;
  // The grid covers the track's painted extent, from the origin.
  double origin_x_m_ = 0.0;
  double origin_y_m_ = 0.0;
  std::int64_t tiles_x_ = 0;
  std::int64_t tiles_y_ = 0;
  enum class TileState : std::uint8_t { kUnknown, kBare, kRasterised };
  mutable std::vector<TileState> state_;
  mutable std::vector<std::unique_ptr<Tile>> tiles_;
  mutable std::size_t tiles_rasterised_ = 0;
};

}  // namespace cyclops::sim
