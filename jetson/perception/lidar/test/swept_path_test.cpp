#include "cyclops/perception/swept_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cyclops/interfaces/truck_geometry.hpp"

namespace cyclops::perception {
namespace {

const TruckGeometry kGeometry;

const double kLidarForwardM = TruckGeometry{}.lidar_forward_m;

// The outline of a box (length along, width across the path) centred on the rear axle's arc
// of curvature k at arc length s from the lidar, `offset_m` to its left, sampled every 5 mm,
// as returns in the rear-axle frame.
std::vector<ScanPoint> BoxOnArc(double k, double s_m, double offset_m, double length_m = 0.3,
                                double width_m = 0.2) {
  std::vector<ScanPoint> points;
  for (double a = -0.5 * length_m; a <= 0.5 * length_m; a += 0.005) {
    for (double b = -0.5 * width_m; b <= 0.5 * width_m; b += 0.005) {
      const bool edge =
          std::fabs(a) > 0.5 * length_m - 0.005 || std::fabs(b) > 0.5 * width_m - 0.005;
      if (!edge) {
        continue;
      }
      // Along the arc from the rear axle, then across it.
      const double along = kLidarForwardM + s_m + a;
      const double across = offset_m + b;
      double x = along;
      double y = across;
      if (std::fabs(k) > 1e-9) {
        const double phi = along * k;
        const double r = 1.0 / k - across;
        x = r * std::sin(phi);
        y = 1.0 / k - r * std::cos(phi);
      }
      ScanPoint p;
      p.position = {x, y};
      points.push_back(p);
    }
  }
  return points;
}

TEST(SweptPath, AnObstacleOffTheLaneCentreButInTheTrucksPathIsFound) {
  const auto found = NearestInSweptPath(BoxOnArc(0.0, 1.5, 0.12), 0.0, kGeometry);
  ASSERT_TRUE(found.has_value());
  EXPECT_NEAR(found->distance_m, 1.35, 0.01);  // its near face
}

TEST(SweptPath, AnObstacleBesideThePathIsNot) {
  EXPECT_FALSE(NearestInSweptPath(BoxOnArc(0.0, 1.5, 0.35), 0.0, kGeometry).has_value());
  EXPECT_FALSE(NearestInSweptPath(BoxOnArc(0.0, 1.5, -0.35), 0.0, kGeometry).has_value());
}

// In a bend an obstacle on the truck's path lies well to the side of its straight axis, and
// one on the straight axis lies off its path: the corridor follows the bend.
TEST(SweptPath, TheCorridorFollowsTheBend) {
  const double k = 1.0 / 5.425;
  for (const double offset : {-0.12, 0.0, 0.12}) {
    const auto found = NearestInSweptPath(BoxOnArc(k, 2.0, offset), k, kGeometry);
    ASSERT_TRUE(found.has_value()) << offset;
    EXPECT_NEAR(found->distance_m, 1.85, 0.02) << offset;
  }
  EXPECT_FALSE(NearestInSweptPath(BoxOnArc(0.0, 2.0, 0.0), k, kGeometry).has_value());
  // A right bend too.
  EXPECT_TRUE(NearestInSweptPath(BoxOnArc(-k, 2.0, -0.12), -k, kGeometry).has_value());
}

TEST(SweptPath, TheTrailersOffTrackingWidensTheInsideOfABend) {
  const double k = 1.0 / 5.425;
  // 0.09 + 0.04 outside; 0.038 more inside (0.64^2 k / 2).
  EXPECT_TRUE(NearestInSweptPath(BoxOnArc(k, 2.0, 0.25, 0.3, 0.2), k, kGeometry).has_value());
  EXPECT_FALSE(NearestInSweptPath(BoxOnArc(k, 2.0, -0.25, 0.3, 0.2), k, kGeometry).has_value());
}

TEST(SweptPath, LoneReturnsAndThingsBehindOrFarAreNotObstacles) {
  // Returns in the rear-axle frame, 1.0, 1.2 and 1.1 m ahead of the lidar.
  std::vector<ScanPoint> noise(2);
  noise[0].position = {kLidarForwardM + 1.0, 0.0};
  noise[1].position = {kLidarForwardM + 1.2, 0.01};
  EXPECT_FALSE(NearestInSweptPath(noise, 0.0, kGeometry).has_value());
  noise.resize(3);
  noise[2].position = {kLidarForwardM + 1.1, -0.02};
  const auto three = NearestInSweptPath(noise, 0.0, kGeometry);
  ASSERT_TRUE(three.has_value());
  EXPECT_NEAR(three->distance_m, 1.2, 1e-9);  // the third nearest
  EXPECT_FALSE(NearestInSweptPath(BoxOnArc(0.0, -1.0, 0.0), 0.0, kGeometry).has_value());
  EXPECT_FALSE(NearestInSweptPath(BoxOnArc(0.0, 4.5, 0.0), 0.0, kGeometry).has_value());
}

}  // namespace
}  // namespace cyclops::perception
