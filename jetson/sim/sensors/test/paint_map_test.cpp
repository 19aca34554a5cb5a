#include "cyclops/sim/paint_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace cyclops::sim {
namespace {

TEST(PaintMap, SamplesTheTracksCoverage) {
  const Track track("oval", {KTrackOval()});
  const PaintMap map(track);
  const Road& oval = track.roads().front();
  for (double s = 0.0; s < oval.length_m(); s += 0.5) {
    // The middle of a line, bare floor in a lane, the divider's dashes and gaps.
    EXPECT_NEAR(map.Sample(oval.PointAt(s, 0.35).x_m, oval.PointAt(s, 0.35).y_m), 1.0f, 1e-3f);
    EXPECT_EQ(map.Sample(oval.PointAt(s, 0.2).x_m, oval.PointAt(s, 0.2).y_m), 0.0f);
    for (double offset : {-0.36, -0.005, 0.0, 0.0095, 0.362}) {
      const Vec2 p = oval.PointAt(s + 0.013, offset);
      EXPECT_NEAR(map.Sample(p.x_m, p.y_m), track.PaintCoverage(p, map.texel_m()), 0.26)
          << s << " " << offset;
    }
  }
  // Far off the track: bare, and free.
  EXPECT_EQ(map.Sample(100.0, 100.0), 0.0f);
}

void CheckEveryTexel(const Track& track, const PaintMap& map) {
  const auto columns = static_cast<int>(std::lround(map.width_m() / map.texel_m()));
  const auto rows = static_cast<int>(std::lround(map.height_m() / map.texel_m()));
  int painted = 0;
  int wrong = 0;
  // Every third row, whole: the rasteriser skips along rows.
  for (int j = 0; j < rows; j += 3) {
    for (int i = 0; i < columns; ++i) {
      const Vec2 p{map.origin_x_m() + (i + 0.5) * map.texel_m(),
                   map.origin_y_m() + (j + 0.5) * map.texel_m()};
      const double expected = std::round(255.0 * track.PaintCoverage(p, map.texel_m())) / 255.0;
      const double sampled = map.Sample(p.x_m, p.y_m);
      painted += expected > 0.0 ? 1 : 0;
      wrong += std::fabs(sampled - expected) > 1e-4 ? 1 : 0;
    }
  }
  EXPECT_GT(painted, 2000) << track.name();  // 2 cm lines at 4 mm texels
  EXPECT_EQ(wrong, 0) << track.name();
}

// Every texel is its centre's coverage, rounded to 8 bits: skipping the bare floor around a
// texel while rasterising skips nothing painted, on the oval's straights, arcs and joints, and
// on an open S-curve's reversal and ends.
TEST(PaintMap, EveryTexelIsItsCentresCoverage) {
  for (const Track& track : {Track("oval", {KTrackOval()}), Track("s", {SCurveRoad(2.0, 1.2)})}) {
    const PaintMap map(track);
    CheckEveryTexel(track, map);
  }
}

TEST(PaintMap, RasterisesOnlyTheTilesLookedAtThatHoldPaint) {
  const Track track("oval", {KTrackOval()});
  const PaintMap map(track);
  EXPECT_EQ(map.tiles_rasterised(), 0u);
  const Road& oval = track.roads().front();
  // A lane centre is 17.5 cm from the nearest line: its tile may or may not hold paint, but a
  // point in the oval's infield never does.
  const Vec2 infield = oval.PointAt(3.0, 2.0);
  EXPECT_EQ(map.Sample(infield.x_m, infield.y_m), 0.0f);
  EXPECT_EQ(map.tiles_rasterised(), 0u);
  const Vec2 line = oval.PointAt(3.0, 0.35);
  EXPECT_GT(map.Sample(line.x_m, line.y_m), 0.99f);
  EXPECT_EQ(map.tiles_rasterised(), 1u);
}

// A rectangle called bare has no paint at any point of it, edges included; one that reaches a
// line is not bare. Squares of a floor tile's size are laid over the oval and around it, each
// sampled a texel apart (a painted texel colours an open square two texels wide).
TEST(PaintMap, ABareRectangleSamplesNoPaintAnywhere) {
  const Track track("oval", {KTrackOval()});
  const PaintMap map(track);
  const double side_m = 64 * map.texel_m();
  int bare = 0;
  int painted = 0;
  for (double y = map.origin_y_m() - 0.5; y < map.origin_y_m() + map.height_m() + 0.5; y += 0.73) {
    for (double x = map.origin_x_m() - 0.5; x < map.origin_x_m() + map.width_m() + 0.5; x += 0.83) {
      float most = 0.0f;
      for (double v = 0.0; v <= side_m + 1e-12; v += map.texel_m()) {
        for (double u = 0.0; u <= side_m + 1e-12; u += map.texel_m()) {
          most = std::max(most, map.Sample(x + u, y + v));
        }
      }
      if (map.BareWithin(x, y, x + side_m, y + side_m)) {
        ++bare;
        ASSERT_EQ(most, 0.0f) << "called bare at " << x << ", " << y;
      } else {
        painted += most > 0.0f ? 1 : 0;
      }
    }
  }
  EXPECT_GT(bare, 50);
  EXPECT_GT(painted, 50);
  EXPECT_TRUE(map.BareWithin(100.0, 100.0, 101.0, 101.0));  // far off the map
}

}  // namespace
}  // namespace cyclops::sim
