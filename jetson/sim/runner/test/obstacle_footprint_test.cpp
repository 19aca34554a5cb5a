#include "cyclops/sim/obstacle_footprint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cyclops/sim/track.hpp"

namespace cyclops::sim {
namespace {

ObstacleSpec At(double s_m, double lateral_m) {
  ObstacleSpec o;
  o.s_m = s_m;
  o.lateral_m = lateral_m;
  o.length_m = 0.4;
  o.width_m = 0.1;
  return o;
}

TEST(ObstacleFootprint, SitsOnTheLaneOfAStraightAtItsArcLength) {
  const Road road = StraightRoad(10.0);
  const Lane& outer = *road.FindLane("outer");
  const Box2 box = ObstacleFootprint(At(3.0, 0.05), road, outer);
  EXPECT_NEAR(box.centre.x_m, 3.0, 1e-12);
  EXPECT_NEAR(box.centre.y_m, -0.175 + 0.05, 1e-12);
  EXPECT_NEAR(box.heading_rad, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(box.length_m, 0.4);
  EXPECT_DOUBLE_EQ(box.width_m, 0.1);
}

TEST(ObstacleFootprint, FollowsTheRoadsHeadingInACurve) {
  // A quarter of the way round a counter-clockwise circle about the origin: heading +y, and
  // the left of the lane is towards the centre.
  const double r = 2.0;
  const Road road = CircleRoad(r);
  const Lane& outer = *road.FindLane("outer");
  const Box2 box = ObstacleFootprint(At(0.5 * std::numbers::pi * r, 0.05), road, outer);
  EXPECT_NEAR(box.centre.x_m, r + 0.175 - 0.05, 1e-9);
  EXPECT_NEAR(box.centre.y_m, 0.0, 1e-9);
  EXPECT_NEAR(box.heading_rad, 0.5 * std::numbers::pi, 1e-9);
}

TEST(ObstacleFootprint, LocatesBackToItsArcLengthAndOffsetOnTheOval) {
  const Road oval = KTrackOval();
  const Lane& inner = *oval.FindLane("inner");
  for (const double s : {3.0, 9.5, 14.0, 30.0}) {
    const Box2 box = ObstacleFootprint(At(s, -0.08), oval, inner);
    const RoadPoint p = oval.Locate(box.centre);
    EXPECT_NEAR(p.s_m, s, 1e-9) << s;
    EXPECT_NEAR(p.offset_m, inner.offset_m - 0.08, 1e-9) << s;
    EXPECT_NEAR(WrapAngle(box.heading_rad - p.heading_rad), 0.0, 1e-9) << s;
  }
}

}  // namespace
}  // namespace cyclops::sim
