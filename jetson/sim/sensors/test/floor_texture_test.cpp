#include "cyclops/sim/floor_texture.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "cyclops/common/testing/vector_paths.hpp"

namespace cyclops::sim {
namespace {

struct Oval {
  Track track{"oval", {KTrackOval()}};
  PaintMap paint{track};
  const Road& road() const { return track.roads().front(); }
};

// Each vector path, compared with the one-point path.
class FloorTexturePath : public VectorPathTest {};

TEST(FloorTexture, ShowsThePaintOnTheFloorsLevel) {
  const Oval oval;
  const FloorTexture clean(oval.paint, {.mottle = 0.0}, 1);
  for (double s = 0.0; s < oval.road().length_m(); s += 0.7) {
    const Vec2 line = oval.road().PointAt(s, 0.35);  // the middle of the outer edge line
    const Vec2 lane = oval.road().PointAt(s, 0.2);
    EXPECT_NEAR(clean.Level(line.x_m, line.y_m), 215.0f, 0.5f) << s;
    EXPECT_NEAR(clean.Level(lane.x_m, lane.y_m), 85.0f, 0.5f) << s;
  }
  // The mottle varies the floor by its relative contrast, and the seed draws it.
  const FloorTexture a(oval.paint, {}, 1);
  const FloorTexture b(oval.paint, {}, 2);
  double spread = 0.0;
  double differs = 0.0;
  for (double s = 0.0; s < 5.0; s += 0.013) {
    const Vec2 p = oval.road().PointAt(s, 0.2);
    const float level = a.Level(p.x_m, p.y_m);
    EXPECT_NEAR(level, 85.0f, 85.0f * 0.12f + 0.5f);
    spread = std::max(spread, static_cast<double>(std::fabs(level - 85.0f)));
    differs += static_cast<double>(std::fabs(level - b.Level(p.x_m, p.y_m)));
  }
  EXPECT_GT(spread, 3.0);
  EXPECT_GT(differs, 10.0);
}

TEST(FloorTexture, BakesOnlyTheTilesLookedAt) {
  const Oval oval;
  const FloorTexture floor(oval.paint, {}, 1);
  EXPECT_EQ(floor.tiles_baked(), 0u);
  const Vec2 p = oval.road().PointAt(3.0, 0.1);
  const float once = floor.Level(p.x_m, p.y_m);
  EXPECT_EQ(floor.tiles_baked(), 1u);
  EXPECT_EQ(floor.Level(p.x_m, p.y_m), once);
  EXPECT_EQ(floor.tiles_baked(), 1u);
  // Far beyond the track: computed point by point, nothing baked.
  EXPECT_NEAR(floor.Level(500.0, -500.0), 85.0f, 85.0f * 0.12f + 0.5f);
  EXPECT_EQ(floor.tiles_baked(), 1u);
}

// The far detail: texels four times as wide, the 2 cm lines still there (blurred by the wider
// texels), and the floor within the fine octave's share of the mottle of the full detail's
// (the same seed: the same phases).
TEST(FloorTexture, TheFarDetailKeepsTheLinesAndTheCoarseMottle) {
  const Oval oval;
  const FloorTexture near(oval.paint, {}, 1);
  const FloorTexture far(oval.paint, {}, 1, FloorDetail::Far());
  EXPECT_DOUBLE_EQ(far.texel_m(), 4.0 * near.texel_m());
  double differs = 0.0;
  int n = 0;
  for (double s = 0.0; s < oval.road().length_m(); s += 0.31) {
    const Vec2 line = oval.road().PointAt(s, 0.35);
    EXPECT_GT(far.Level(line.x_m, line.y_m), 150.0f) << s;  // above halfway to the paint
    const Vec2 lane = oval.road().PointAt(s, 0.2);
    const float gap = std::fabs(far.Level(lane.x_m, lane.y_m) - near.Level(lane.x_m, lane.y_m));
    EXPECT_LT(gap, 0.6f * 0.12f * 85.0f + 1.5f) << s;
    differs += static_cast<double>(gap);
    ++n;
  }
  EXPECT_GT(differs / n, 0.5);  // the fine octave is gone, not the texture
}

// The vector paths (sixteen or eight at a time, baking with AVX2 too) and the one-point path
// give the same bits, for
// points on baked and unbaked tiles, off the grid, and without a floor point (NaN).
TEST_P(FloorTexturePath, VectorisedSpansMatchTheOnePointPathBitForBit) {
  const Oval oval;
  const VectorWidth width = GetParam();
  FloorTexture vectorised(oval.paint, {}, 3);
  vectorised.AllowVectors(width);
  FloorTexture one_point(oval.paint, {}, 3);
  one_point.AllowVectors(false);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> offset_m(-2.5f, 2.5f);
  std::uniform_real_distribution<float> ahead_m(0.2f, 6.0f);
  std::bernoulli_distribution no_floor(0.05);
  constexpr int kPoints = 203;  // not a multiple of eight: a tail
  std::vector<float> fx(kPoints);
  std::vector<float> fy(kPoints);
  std::vector<float> otherwise(kPoints);
  for (int trial = 0; trial < 200; ++trial) {
    const Pose2 truck = oval.road().PoseAt(0.37 * trial);
    for (int i = 0; i < kPoints; ++i) {
      fx[static_cast<std::size_t>(i)] =
          no_floor(rng) ? std::numeric_limits<float>::quiet_NaN() : ahead_m(rng);
      fy[static_cast<std::size_t>(i)] = offset_m(rng);
      otherwise[static_cast<std::size_t>(i)] = static_cast<float>(i % 3) - 1.0f;
    }
    // Every tenth trial far away, mostly off the grid.
    const double far = trial % 10 == 0 ? 40.0 : 0.0;
    const double texel = vectorised.texel_m();
    const auto gx0 =
        static_cast<float>((truck.position.x_m + far - vectorised.origin_x_m()) / texel - 0.5);
    const auto gy0 =
        static_cast<float>((truck.position.y_m - vectorised.origin_y_m()) / texel - 0.5);
    const auto c = static_cast<float>(std::cos(truck.heading_rad) / texel);
    const auto s = static_cast<float>(std::sin(truck.heading_rad) / texel);
    std::vector<float> a(kPoints, 0.0f);
    std::vector<float> b(kPoints, 0.0f);
    vectorised.SampleRotated(gx0, gy0, c, s, fx.data(), fy.data(), otherwise.data(), kPoints,
                             a.data());
    one_point.SampleRotated(gx0, gy0, c, s, fx.data(), fy.data(), otherwise.data(), kPoints,
                            b.data());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(std::bit_cast<std::uint32_t>(a[i]), std::bit_cast<std::uint32_t>(b[i]))
          << "width " << static_cast<int>(width) << " trial " << trial << " point " << i << ": "
          << a[i] << " vs " << b[i];
      if (std::isnan(fx[i])) {
        EXPECT_EQ(a[i], otherwise[i]);
      }
    }
  }
}

// Runs as a camera's rows sample them: points a fraction of a texel apart, so that most eights
// lie in one tile, along lines that cross the whole grid and its edges (just inside and just
// outside the first row and column of tiles), straight and slanted, at both details.
TEST_P(FloorTexturePath, DenseRunsAcrossTheGridsEdgesMatchTheOnePointPathBitForBit) {
  const Oval oval;
  const VectorWidth width = GetParam();
  for (const FloorDetail detail : {FloorDetail{}, FloorDetail::Far()}) {
    FloorTexture vectorised(oval.paint, {}, 5, detail);
    vectorised.AllowVectors(width);
    FloorTexture one_point(oval.paint, {}, 5, detail);
    one_point.AllowVectors(false);
    const double texel = vectorised.texel_m();
    const double length_m = std::max(oval.paint.width_m(), oval.paint.height_m()) + 12.0;
    const auto points = static_cast<std::size_t>(length_m / (0.4 * texel)) + 3;
    std::vector<float> fx(points);
    std::vector<float> fy(points, 0.0f);
    const std::vector<float> otherwise(points, -7.0f);
    for (std::size_t i = 0; i < points; ++i) {
      fx[i] = static_cast<float>(0.4 * texel * static_cast<double>(i));
    }
    // Where the lines start, in texels from the grid's first texel centre: beside its lower
    // and left edges (-0.5 is the edge itself), and across its first tile's boundary.
    const std::vector<float> across = {-1.5f, -0.51f, -0.49f, 0.3f, 63.6f, 64.2f};
    const auto start = static_cast<float>(-2.0 / texel);
    for (const double heading : {0.0, 0.5 * std::numbers::pi, 0.3}) {
      const auto c = static_cast<float>(std::cos(heading) / texel);
      const auto s = static_cast<float>(std::sin(heading) / texel);
      for (const float lateral : across) {
        // Along x at `lateral` texels up; along y at `lateral` texels right.
        const float gx0 = heading == 0.0 ? start : lateral;
        const float gy0 = heading == 0.0 ? lateral : start;
        std::vector<float> a(points, 0.0f);
        std::vector<float> b(points, 0.0f);
        vectorised.SampleRotated(gx0, gy0, c, s, fx.data(), fy.data(), otherwise.data(),
                                 static_cast<int>(points), a.data());
        one_point.SampleRotated(gx0, gy0, c, s, fx.data(), fy.data(), otherwise.data(),
                                static_cast<int>(points), b.data());
        for (std::size_t i = 0; i < points; ++i) {
          ASSERT_EQ(std::bit_cast<std::uint32_t>(a[i]), std::bit_cast<std::uint32_t>(b[i]))
              << "width " << static_cast<int>(width) << " texel " << texel << " heading " << heading
              << " from " << lateral << " point " << i << ": " << a[i] << " vs " << b[i];
        }
      }
    }
    EXPECT_GT(vectorised.tiles_baked(), 100u);
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, FloorTexturePath, VectorPathsOnly(), VectorPathName);

// A floor with no roads has no tiles: the vector path finds every point off the grid.
TEST(FloorTexture, WithoutRoadsEveryPathShadesPointByPoint) {
  const Track empty("empty", {});
  const PaintMap paint(empty);
  const FloorTexture vectorised(paint, {}, 2);
  FloorTexture one_point(paint, {}, 2);
  one_point.AllowVectors(false);
  std::vector<float> fx(37);
  std::vector<float> fy(37);
  for (std::size_t i = 0; i < fx.size(); ++i) {
    fx[i] = 0.25f * static_cast<float>(i);
    fy[i] = -0.5f * static_cast<float>(i);
  }
  const std::vector<float> otherwise(fx.size(), 0.0f);
  std::vector<float> a(fx.size());
  std::vector<float> b(fx.size());
  vectorised.SampleRotated(3.0f, -2.0f, 0.8f, 0.6f, fx.data(), fy.data(), otherwise.data(), 37,
                           a.data());
  one_point.SampleRotated(3.0f, -2.0f, 0.8f, 0.6f, fx.data(), fy.data(), otherwise.data(), 37,
                          b.data());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint32_t>(a[i]), std::bit_cast<std::uint32_t>(b[i])) << i;
    EXPECT_GT(a[i], 50.0f) << i;  // the grey floor, not `otherwise`
  }
  EXPECT_EQ(vectorised.tiles_baked(), 0u);
}

}  // namespace
}  // namespace cyclops::sim
