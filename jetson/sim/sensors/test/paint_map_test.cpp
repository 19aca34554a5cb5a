#include "cyclops/sim/paint_map.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace cyclops::sim
