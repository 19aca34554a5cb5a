// TruckPerception is the glue between the sensors and the stack: the lidar's mount from the
// truck geometry, the tracked trailer handed to the lane detector as its dynamic ROI (in the
// rear-axle frame), the leader's swept-path search, and camera health gating the lane.

#include "cyclops/truck/truck_perception.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/core.hpp>
#include <vector>

#include "cyclops/interfaces/truck_geometry.hpp"
#include "cyclops/sim/lidar.hpp"

namespace cyclops::truck {
namespace {

constexpr int kBeams = 1600;
constexpr double kScanPeriodS = 0.1;

// A trailer's body whose rear face is centred `gap_m` ahead of the lidar and `lateral_m` left.
std::vector<sim::Segment2> TrailerAhead(double gap_m, double lateral_m, double width_m) {
  const Vec2 rl{gap_m, lateral_m + 0.5 * width_m};
  const Vec2 rr{gap_m, lateral_m - 0.5 * width_m};
  const Vec2 fl = rl + Vec2{0.6, 0.0};
  const Vec2 fr = rr + Vec2{0.6, 0.0};
  return {{rr, rl}, {rl, fl}, {fl, fr}, {fr, rr}};
}

// One revolution from the lidar (its frame: x forward), NaN where nothing returns.
std::vector<float> Scan(const std::vector<sim::Segment2>& world) {
  std::vector<float> ranges(static_cast<std::size_t>(kBeams));
  const double increment = 2.0 * std::numbers::pi / kBeams;
  for (int i = 0; i < kBeams; ++i) {
    const double r = sim::LidarSimulator::Cast({0.0, 0.0}, i * increment, world);
    ranges[static_cast<std::size_t>(i)] =
        r <= 12.0 ? static_cast<float>(r) : std::numeric_limits<float>::quiet_NaN();
  }
  return ranges;
}

TimePoint At(double t_s) {
  return TimePoint(std::chrono::duration_cast<Duration>(std::chrono::duration<double>(t_s)));
}

TruckPerceptionConfig Follower(const TruckGeometry& geometry) {
  TruckPerceptionConfig c;
  c.geometry = geometry;
  c.lane.roi_mode = perception::RoiMode::kRows;
  return c;
}

// Scans until the tracker reports; the estimate of the last scan.
std::optional<TrailerEstimate> Track(TruckPerception& p, const std::vector<float>& ranges,
                                     int scans = 6) {
  std::optional<TrailerEstimate> last;
  for (int k = 0; k < scans; ++k) {
    const double t = k * kScanPeriodS;
    last = p.OnScan(0.0, 2.0 * std::numbers::pi / kBeams, ranges, At(t));
  }
  return last;
}

TEST(TruckPerception, AFollowerReportsTheGapFromItsLidarWhereverTheGeometryMountsIt) {
  const std::vector<float> ranges = Scan(TrailerAhead(0.8, 0.02, TruckGeometry{}.trailer_width_m));
  for (const double lidar_forward_m : {0.30, 0.55}) {
    TruckGeometry geometry;
    geometry.lidar_forward_m = lidar_forward_m;
    Result<TruckPerception> p = TruckPerception::Create(Follower(geometry));
    ASSERT_TRUE(p.ok()) << p.status().message();
    const std::optional<TrailerEstimate> est = Track(*p, ranges);
    ASSERT_TRUE(est.has_value()) << "lidar " << lidar_forward_m << " m ahead of the axle";
    EXPECT_NEAR(est->gap_m, 0.8, 0.01);
    EXPECT_NEAR(est->lateral_m, 0.02, 0.01);
    EXPECT_EQ(est->stamp, At(5 * kScanPeriodS));
  }
}

TEST(TruckPerception, TheTrackedTrailerCutsTheLaneViewAtItsFaceInTheRearAxleFrame) {
  const TruckGeometry geometry;
  Result<TruckPerception> p = TruckPerception::Create(Follower(geometry));
  ASSERT_TRUE(p.ok()) << p.status().message();
  ASSERT_TRUE(Track(*p, Scan(TrailerAhead(0.8, 0.0, geometry.trailer_width_m))).has_value());
  const perception::BirdsEyeCalibration calibration;
  const cv::Mat grey(calibration.intrinsics.height_px, calibration.intrinsics.width_px, CV_8UC1,
                     cv::Scalar(90));
  (void)p->OnFrame(grey, At(0.6), 0.8);
  ASSERT_NE(p->lane_debug(), nullptr);
  // Rows cut from the far edge down to the face, less the ROI's margin: the face is the lidar's
  // place plus the gap ahead of the rear axle, where the view is drawn from.
  const Result<perception::BirdsEyeView> view = perception::BirdsEyeView::Create(calibration);
  ASSERT_TRUE(view.ok());
  const double face_m = geometry.lidar_forward_m + p->trailer().gap_m;
  const int expected_row = static_cast<int>(
      std::ceil(view->RowOfForward(face_m - perception::LaneDetectorParams{}.roi_margin_m)));
  EXPECT_EQ(p->lane_debug()->first_row, expected_row);
  EXPECT_GT(p->lane_debug()->first_row, 0);
}

TEST(TruckPerception, TheLeaderReportsTheNearestReturnInTheSweptPathEveryScan) {
  TruckPerceptionConfig c;
  c.obstacle_path = perception::SweptPathParams{};
  Result<TruckPerception> p = TruckPerception::Create(c);
  ASSERT_TRUE(p.ok()) << p.status().message();
  // A box in the path: seen on the first scan (no track to confirm).
  const std::optional<TrailerEstimate> in_path =
      p->OnScan(0.0, 2.0 * std::numbers::pi / kBeams, Scan(TrailerAhead(1.5, 0.05, 0.1)), At(0.0));
  ASSERT_TRUE(in_path.has_value());
  EXPECT_NEAR(in_path->gap_m, 1.5, 0.01);
  // Beside the path (the tractor's half width and the margin): nothing.
  const double beside_m = 0.5 * TruckGeometry{}.tractor_width_m + 0.04 + 0.1;
  EXPECT_FALSE(p->OnScan(0.0, 2.0 * std::numbers::pi / kBeams,
                         Scan(TrailerAhead(1.5, beside_m, 0.1)), At(0.1))
                   .has_value());
}

TEST(TruckPerception, AMalformedScanIsCountedAndReportsNothing) {
  Result<TruckPerception> p = TruckPerception::Create(Follower(TruckGeometry{}));
  ASSERT_TRUE(p.ok());
  const std::vector<float> ranges(16, 1.0f);
  EXPECT_FALSE(p->OnScan(0.0, 0.0, ranges, At(0.0)).has_value());  // no increment
  EXPECT_EQ(p->scans_rejected(), 1u);
}

TEST(TruckPerception, ABlackCameraYieldsNoLaneAndSaysSo) {
  Result<TruckPerception> p = TruckPerception::Create(Follower(TruckGeometry{}));
  ASSERT_TRUE(p.ok());
  const perception::BirdsEyeCalibration calibration;
  const cv::Mat black(calibration.intrinsics.height_px, calibration.intrinsics.width_px, CV_8UC3,
                      cv::Scalar(0, 0, 0));
  for (int k = 0; k < 30; ++k) {
    const double t = k / 30.0;
    EXPECT_FALSE(p->OnFrame(black, At(t), 0.8).has_value());
  }
  EXPECT_FALSE(p->Camera(At(1.0)).healthy);
}

}  // namespace
}  // namespace cyclops::truck
