#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "cyclops/perception/scan_segmenter.hpp"
#include "scan_fixture.hpp"

namespace cyclops::perception {
namespace {

using lidar_test::Box;
using lidar_test::kDeg;
using lidar_test::kTrailerWidthM;
using lidar_test::Render;

TEST(ScanSegmenter, FaceAcrossTheSeamIsOneSegment) {
  // Beam 0 points straight at the face: a full-turn scan cuts it in two unless the walk
  // starts outside the sector.
  LidarTrackerParams params;
  ScanSegmenter seg(params);
  const auto scan = Render(Box({0.8, 0.0}, 0.0), 1000);
  ASSERT_TRUE(seg.Segment(scan.View(0.0)).ok());
  ASSERT_EQ(seg.clusters().size(), 1U);
  ASSERT_EQ(seg.segments().size(), 1U);
  const LineSegment& s = seg.segments()[0];
  EXPECT_NEAR(s.centre.x_m, 0.8, 1e-6);
  EXPECT_NEAR(s.centre.y_m, 0.0, 1e-6);
  EXPECT_NEAR(s.normal.x_m, -1.0, 1e-9);
  // 0.8 m * 0.36 deg = 5.0 mm spacing: 35 points, within one spacing of the true width.
  EXPECT_EQ(s.points(), 35);
  EXPECT_NEAR(s.length_m, kTrailerWidthM, 0.005);
}

TEST(ScanSegmenter, WholeTurnInSectorStartsAtAGap) {
  LidarTrackerParams params;
  params.sector_half_angle_rad = std::numbers::pi;
  ScanSegmenter seg(params);
  const auto scan = Render(Box({0.8, 0.0}, 0.0), 1000);
  ASSERT_TRUE(seg.Segment(scan.View(0.0)).ok());
  // The box's rear face; the sides and front are hidden.
  ASSERT_EQ(seg.clusters().size(), 1U);
  EXPECT_EQ(seg.segments()[0].points(), 35);
}

TEST(ScanSegmenter, MissingBeamsInsideAFaceDoNotCutIt) {
  LidarTrackerParams params;
  ScanSegmenter seg(params);
  auto scan = Render(Box({1.0, 0.0}, 0.0), 1000);
  scan.ranges_m[2] = std::numeric_limits<float>::quiet_NaN();
  scan.ranges_m[998] = std::numeric_limits<float>::infinity();
  scan.ranges_m[5] = 0.01F;  // below min range
  ASSERT_TRUE(seg.Segment(scan.View(0.0)).ok());
  ASSERT_EQ(seg.clusters().size(), 1U);
  EXPECT_EQ(seg.segments().size(), 1U);
}

TEST(ScanSegmenter, LShapeSplitsIntoRearAndSideFaces) {
  LidarTrackerParams params;
  ScanSegmenter seg(params);
  // Turned left ahead on a curve: the left side shows (see tracker_test for the geometry).
  const auto scan = Render(Box({0.8, 0.1}, 30.0 * kDeg, kTrailerWidthM, 0.6), 3600);
  ASSERT_TRUE(seg.Segment(scan.View(0.0)).ok());
  ASSERT_EQ(seg.clusters().size(), 1U);
  ASSERT_EQ(seg.segments().size(), 2U);
  const Cluster& c = seg.clusters()[0];
  const LineSegment& face = seg.segments()[static_cast<std::size_t>(c.face_segment)];
  // Rear face normal points back along the trailer's heading.
  EXPECT_NEAR(face.normal.x_m, -std::cos(30.0 * kDeg), 1e-6);
  EXPECT_NEAR(face.normal.y_m, -std::sin(30.0 * kDeg), 1e-6);
  EXPECT_NEAR(face.length_m, kTrailerWidthM, 0.003);
}

TEST(ScanSegmenter, SmallGroupsAreDroppedAndSeparateObjectsStaySeparate) {
  LidarTrackerParams params;
  ScanSegmenter seg(params);
  std::vector<sim::Segment2> world = Box({0.8, 0.0}, 0.0);
  lidar_test::Append(world, Box({1.2, 0.25}, 0.0));  // beside and behind: another object
  lidar_test::Append(world, Box({0.6, -0.3}, 0.0, 0.01, 0.01));  // a 1 cm speck: 1-2 returns
  const auto scan = Render(world, 1000);
  ASSERT_TRUE(seg.Segment(scan.View(0.0)).ok());
  EXPECT_EQ(seg.clusters().size(), 2U);
  EXPECT_GT(seg.dropped_points(), 0U);
  for (const ScanPoint& p : seg.points()) {
    EXPECT_GT(p.position.x_m, 0.7);  // the speck's returns are not kept
  }
}

TEST(ScanSegmenter, RefusesMalformedScans) {
  LidarTrackerParams params;
  ScanSegmenter seg(params);
  std::vector<float> ranges(100, 1.0F);
  EXPECT_FALSE(seg.Segment({0.0, 0.0, 0.0, ranges, 0.1, 5.0}).ok());
  EXPECT_FALSE(seg.Segment({0.0, 0.0, std::nan(""), ranges, 0.1, 5.0}).ok());
  EXPECT_FALSE(seg.Segment({0.0, 0.0, 0.1, ranges, 0.1, 5.0}).ok());  // 10 rad of sweep
  EXPECT_FALSE(seg.Segment({0.0, 0.0, 0.01, ranges, 5.0, 0.1}).ok());
  EXPECT_FALSE(seg.Segment({0.0, 0.0, 0.01, {}, 0.1, 5.0}).ok());
  EXPECT_TRUE(seg.Segment({0.0, -0.5, 0.01, ranges, 0.1, 5.0}).ok());
}

}  // namespace
}  // namespace cyclops::perception
