#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cyclops/perception/lidar_tracker.hpp"
#include "scan_fixture.hpp"

namespace cyclops::perception {
namespace {

using lidar_test::Box;
using lidar_test::kDeg;
using lidar_test::kTrailerWidthM;
using lidar_test::Render;
using lidar_test::SyntheticScan;

constexpr double kPeriodS = 0.1;  // 10 Hz

// Feeds the same scan `count` times at 10 Hz from `t0_s`; returns the last output.
TrailerTrack Feed(LidarTracker& tracker, const SyntheticScan& scan, int count, double t0_s = 0.0,
                  double curvature_per_m = 0.0) {
  TrailerTrack last;
  for (int k = 0; k < count; ++k) {
    Result<TrailerTrack> r = tracker.Update(scan.View(t0_s + k * kPeriodS), curvature_per_m);
    EXPECT_TRUE(r.ok()) << r.status().message();
    if (r.ok()) {
      last = *r;
    }
  }
  return last;
}

TEST(LidarTracker, RearFaceGapAndLateralAreExactWithoutNoise) {
  // 0.1 degree beams: the face centre's lateral position is quantised to half a beam spacing
  // (0.7 mm at 0.8 m), the gap is not (it is the fitted line's).
  struct Case {
    double gap_m, lateral_m, yaw_deg;
  };
  for (const Case c : {Case{0.8, 0.0, 0.0}, Case{0.8, 0.05, 0.0}, Case{1.2, -0.06, 8.0},
                       Case{0.5, 0.03, -12.0}, Case{1.6, 0.1, 5.0}}) {
    LidarTracker tracker;
    const auto scan = Render(Box({c.gap_m, c.lateral_m}, c.yaw_deg * kDeg), 3600);
    const TrailerTrack t = Feed(tracker, scan, 5);
    ASSERT_TRUE(t.valid) << c.gap_m;
    EXPECT_EQ(t.state, TargetState::kTracking);
    EXPECT_NEAR(t.gap_m, c.gap_m, 0.001) << c.gap_m << " " << c.lateral_m << " " << c.yaw_deg;
    EXPECT_NEAR(t.lateral_m, c.lateral_m, 0.001) << c.gap_m << " " << c.lateral_m;
    EXPECT_NEAR(t.bearing_rad, std::atan2(c.lateral_m, c.gap_m), 0.002);
    EXPECT_NEAR(t.width_m, kTrailerWidthM, 0.002);
    EXPECT_NEAR(t.closing_mps, 0.0, 1e-6);
    EXPECT_GT(t.points, 50);
    EXPECT_GT(t.confidence, 0.6);
    EXPECT_DOUBLE_EQ(t.age_s, 0.0);
  }
}

TEST(LidarTracker, GapAtTheRplidarStepIsTheFaceNotACircle) {
  // 0.36 degrees straight ahead: the face line is exact; obstacle_detector's circle centre
  // minus its radius would read 5 cm short here.
  for (const double gap_m : {0.3, 0.8, 1.5, 2.0}) {
    LidarTracker tracker;
    const TrailerTrack t = Feed(tracker, Render(Box({gap_m, 0.0}, 0.0), 1000), 4);
    ASSERT_TRUE(t.valid);
    EXPECT_NEAR(t.gap_m, gap_m, 1e-4);
    EXPECT_NEAR(t.lateral_m, 0.0, 1e-4);
  }
}

TEST(LidarTracker, TrailerCornerInACurveStillGivesTheRearFace) {
  // Ahead on a left curve: the trailer is displaced left and turned left, so its left side
  // shows beside the rear face. A cluster-wide centre (or circle) would sit inside the
  // body; the rear face's centre is what the gap means.
  for (const double yaw_deg : {15.0, 30.0, 40.0}) {
    LidarTracker tracker;
    const double gap_m = 0.8;
    const double lateral_m = 0.1;
    const auto scan = Render(Box({gap_m, lateral_m}, yaw_deg * kDeg, kTrailerWidthM, 0.6), 3600);
    const TrailerTrack t = Feed(tracker, scan, 5);
    ASSERT_TRUE(t.valid) << yaw_deg;
    ASSERT_EQ(tracker.clusters().size(), 1U);
    if (yaw_deg >= 30.0) {
      // At 15 degrees the side is grazed so flatly that its returns are too sparse to group.
      EXPECT_EQ(tracker.segments().size(), 2U) << yaw_deg;
    }
    EXPECT_NEAR(t.gap_m, gap_m, 0.002) << yaw_deg;
    EXPECT_NEAR(t.lateral_m, lateral_m, 0.003) << yaw_deg;
    EXPECT_NEAR(t.width_m, kTrailerWidthM, 0.004) << yaw_deg;
  }
}

TEST(LidarTracker, ASideTooSparseToBeAFaceDoesNotDragTheRearFace) {
  // 1.7 m ahead in a K-Track curve at the RPLidar's step: the trailer turned 19 degrees and
  // 0.42 m to the left shows its left side at grazing incidence, a return every ten
  // centimetres. Those returns are no face of their own and must not join the rear face's.
  for (const double yaw_deg : {14.0, 19.0, 24.0}) {
    LidarTracker tracker;
    const auto scan = Render(Box({1.7, 0.42}, yaw_deg * kDeg, kTrailerWidthM, 0.6), 1000);
    const TrailerTrack t = Feed(tracker, scan, 5, 0.0, 1.0 / 5.25);
    ASSERT_TRUE(t.valid) << yaw_deg;
    EXPECT_NEAR(t.gap_m, 1.7, 0.01) << yaw_deg;
    EXPECT_NEAR(t.lateral_m, 0.42, 0.01) << yaw_deg;
    EXPECT_NEAR(t.width_m, kTrailerWidthM, 0.02) << yaw_deg;
  }
}

TEST(LidarTracker, TheFollowedTrailerIsKeptPastTheLaneGateButNotReplacedByAFartherOne) {
  // Entering a curve the predecessor drifts off the own (still straight) path: past the lane
  // gate (0.15 m), inside the keep gate (0.25 m). The truck beyond it, seen across the curve
  // in the gate, must not take its place; a nearer object cutting in must.
  const std::vector<sim::Segment2> beyond = Box({3.3, 0.0}, 0.0);
  LidarTracker tracker;
  std::vector<sim::Segment2> world = beyond;
  lidar_test::Append(world, Box({1.2, 0.0}, 0.0));
  TrailerTrack t = Feed(tracker, Render(world, 1000), 5);
  ASSERT_TRUE(t.valid);
  const std::uint32_t followed = t.track_id;
  double lateral_m = 0.0;
  for (int k = 1; k <= 5; ++k) {
    lateral_m = 0.045 * k;  // to 0.225 m
    world = beyond;
    lidar_test::Append(world, Box({1.2, lateral_m}, 0.0));
    t = Feed(tracker, Render(world, 1000), 1, 0.4 + k * kPeriodS);
    ASSERT_TRUE(t.valid) << k;
    EXPECT_EQ(t.track_id, followed) << k;
    EXPECT_NEAR(t.gap_m, 1.2, 0.01) << k;
  }
  EXPECT_NEAR(t.lateral_m, lateral_m, 0.03);
  EXPECT_EQ(tracker.counters().target_switches, 0U);
  // A box cuts in at 0.6 m, in the lane: once confirmed, it is the target.
  lidar_test::Append(world, Box({0.6, 0.0}, 0.0));
  t = Feed(tracker, Render(world, 1000), 4, 1.1);
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.gap_m, 0.6, 0.01);
}

TEST(LidarTracker, AFollowedFaceThatJumpsIsReacquiredNotLost) {
  // What the lidar sees of the trailer changes (its side joins the rear face, then splits off):
  // the measured face jumps by more than the association gate (0.2 m) in one scan.
  LidarTracker tracker;
  TrailerTrack t = Feed(tracker, Render(Box({1.2, 0.0}, 0.0), 1000), 5);
  ASSERT_TRUE(t.valid);
  const std::uint32_t followed = t.track_id;
  t = Feed(tracker, Render(Box({1.5, 0.05}, 0.0), 1000), 1, 0.5);
  ASSERT_TRUE(t.valid);
  EXPECT_EQ(t.track_id, followed);
  EXPECT_NEAR(t.gap_m, 1.5, 0.01);  // restarted at the new face, not averaged towards it
  EXPECT_NEAR(t.lateral_m, 0.05, 0.01);
  EXPECT_EQ(tracker.counters().reacquisitions, 1U);
  // Beyond the reacquisition gate (0.4 m) it is another object: the followed track coasts.
  t = Feed(tracker, Render(Box({2.1, 0.05}, 0.0), 1000), 1, 0.6);
  EXPECT_EQ(tracker.counters().reacquisitions, 1U);
  EXPECT_EQ(t.state, TargetState::kCoasting);
  EXPECT_EQ(t.track_id, followed);
  EXPECT_LT(t.gap_m, 1.9);
}

TEST(LidarTracker, WallOutsideTheLaneGateIsIgnored) {
  // A barrier along the lane 0.3 m to the right, and a box on the left verge.
  std::vector<sim::Segment2> world = {{{0.3, -0.3}, {4.0, -0.3}}};
  lidar_test::Append(world, Box({0.6, 0.35}, 0.0));
  LidarTracker tracker;
  TrailerTrack t = Feed(tracker, Render(world, 1000), 6);
  EXPECT_FALSE(t.valid);
  EXPECT_EQ(t.state, TargetState::kSearching);
  EXPECT_TRUE(std::isnan(t.gap_m));
  EXPECT_GE(tracker.tracks().size(), 2U);  // tracked all the same, for a cut-in
  for (const Cluster& c : tracker.clusters()) {
    EXPECT_FALSE(c.in_gate);
  }
  // With a trailer in the lane the wall and the verge box do not get in the way.
  lidar_test::Append(world, Box({1.1, 0.02}, 0.0));
  t = Feed(tracker, Render(world, 1000), 4, 1.0);
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.gap_m, 1.1, 1e-3);
}

TEST(LidarTracker, NearerObjectInTheAdjacentLaneIsNotSelected) {
  std::vector<sim::Segment2> world = Box({0.6, 0.35}, 0.0);  // adjacent lane, nearer
  lidar_test::Append(world, Box({1.0, 0.0}, 0.0));           // own lane
  LidarTracker tracker;
  const TrailerTrack t = Feed(tracker, Render(world, 1000), 5);
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.gap_m, 1.0, 1e-3);
  EXPECT_NEAR(t.lateral_m, 0.0, 1e-3);
}

TEST(LidarTracker, CurvatureBendsTheGate) {
  // 1 m ahead on a 2.5 m radius left curve the path is 0.2 m to the left.
  const double kappa = 0.4;
  const double y_path = (1.0 - std::cos(std::asin(kappa * 1.0))) / kappa;
  const auto scan = Render(Box({1.0, y_path}, std::asin(kappa * 1.0)), 3600);
  LidarTracker straight;
  EXPECT_FALSE(Feed(straight, scan, 5, 0.0, 0.0).valid);
  LidarTracker curved;
  const TrailerTrack t = Feed(curved, scan, 5, 0.0, kappa);
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.gap_m, 1.0, 0.003);
  EXPECT_NEAR(t.lateral_m, y_path, 0.003);
}

TEST(LidarTracker, LostTargetGoesInvalidAfterTheTimeoutWithNoStaleGap) {
  LidarTrackerParams params;  // track_timeout_s 0.3
  LidarTracker tracker(params);
  TrailerTrack t = Feed(tracker, Render(Box({0.9, 0.0}, 0.0), 1000), 5);
  ASSERT_TRUE(t.valid);
  const double last_seen_s = 4 * kPeriodS;
  const auto empty = lidar_test::Empty(1000);
  // Missed at 0.5, 0.6, 0.7 s: predicted, ageing, losing confidence.
  double confidence = t.confidence;
  for (int k = 1; k <= 3; ++k) {
    const double stamp_s = last_seen_s + k * kPeriodS;
    t = *tracker.Update(empty.View(stamp_s));
    ASSERT_TRUE(t.valid) << k;
    EXPECT_EQ(t.state, TargetState::kCoasting);
    EXPECT_NEAR(t.age_s, k * kPeriodS, 1e-9);
    EXPECT_NEAR(t.gap_m, 0.9, 1e-3);
    EXPECT_EQ(t.points, 0);
    EXPECT_LT(t.confidence, confidence);
    confidence = t.confidence;
  }
  // 0.4 s without a measurement > 0.3 s: gone, and it says why.
  t = *tracker.Update(empty.View(last_seen_s + 4 * kPeriodS));
  EXPECT_FALSE(t.valid);
  EXPECT_EQ(t.state, TargetState::kLost);
  EXPECT_EQ(t.loss, TargetLoss::kTimeout);
  EXPECT_TRUE(std::isnan(t.gap_m));
  EXPECT_NEAR(t.age_s, 0.4, 1e-9);
  EXPECT_EQ(t.confidence, 0.0);
  EXPECT_EQ(tracker.counters().target_losses, 1U);
  EXPECT_EQ(tracker.counters().tracks_dropped, 1U);
  // Still lost later, age growing.
  t = *tracker.Update(empty.View(last_seen_s + 10 * kPeriodS));
  EXPECT_FALSE(t.valid);
  EXPECT_EQ(t.state, TargetState::kLost);
  EXPECT_NEAR(t.age_s, 1.0, 1e-9);
  // Reacquired after birth_hits scans.
  t = Feed(tracker, Render(Box({0.7, 0.0}, 0.0), 1000), 3, 2.0);
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.gap_m, 0.7, 1e-3);
  EXPECT_EQ(t.loss, TargetLoss::kNone);
}

TEST(LidarTracker, TargetLeavingTheGateIsReportedAsSuch) {
  LidarTracker tracker;
  ASSERT_TRUE(Feed(tracker, Render(Box({0.9, 0.0}, 0.0), 1000), 5).valid);
  // Steps aside by 0.08 m per scan (within the association gate) until out of the lane.
  TrailerTrack t;
  for (int k = 1; k <= 4; ++k) {
    t = *tracker.Update(Render(Box({0.9, 0.08 * k}, 0.0), 1000).View(0.4 + k * kPeriodS));
  }
  EXPECT_FALSE(t.valid);
  EXPECT_EQ(t.state, TargetState::kLost);
  EXPECT_EQ(t.loss, TargetLoss::kLeftGate);
}

TEST(LidarTracker, NotConfirmedBeforeBirthHits) {
  LidarTracker tracker;
  const auto scan = Render(Box({0.9, 0.0}, 0.0), 1000);
  EXPECT_FALSE(tracker.Update(scan.View(0.0))->valid);
  EXPECT_FALSE(tracker.Update(scan.View(0.1))->valid);
  EXPECT_TRUE(tracker.Update(scan.View(0.2))->valid);
  EXPECT_EQ(tracker.counters().tracks_born, 1U);
  EXPECT_EQ(tracker.counters().tracks_confirmed, 1U);
}

TEST(LidarTracker, ClosingSpeedFromAnApproachingTrailer) {
  LidarTracker tracker;
  TrailerTrack t;
  for (int k = 0; k < 30; ++k) {
    const double gap_m = 1.5 - 0.2 * k * kPeriodS;  // closing at 0.2 m/s
    t = *tracker.Update(Render(Box({gap_m, 0.0}, 0.0), 1000).View(k * kPeriodS));
  }
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.closing_mps, 0.2, 0.01);
  EXPECT_NEAR(t.gap_m, 1.5 - 0.2 * 29 * kPeriodS, 2e-3);
}

TEST(LidarTracker, BackwardsMountedLidarAndOffset) {
  // The original mounts the RPLidar with its -x forward, 0.1 m ahead of the truck origin.
  LidarTrackerParams params;
  params.mount_yaw_rad = std::numbers::pi;
  params.mount_offset = {0.1, 0.0};
  LidarTracker tracker(params);
  // Sensor pose in the world = truck pose (origin, heading 0) composed with the mount.
  const auto scan = Render(Box({1.0, 0.04}, 0.0), 1000, Pose2{{0.1, 0.0}, std::numbers::pi});
  const TrailerTrack t = Feed(tracker, scan, 4);
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.gap_m, 0.9, 1e-3);  // from the lidar
  EXPECT_NEAR(t.lateral_m, 0.04, 3e-3);
}

TEST(LidarTracker, RefusesBackwardStampsAndKeepsTracking) {
  LidarTracker tracker;
  const auto scan = Render(Box({0.9, 0.0}, 0.0), 1000);
  Feed(tracker, scan, 4);
  const Result<TrailerTrack> back = tracker.Update(scan.View(0.1));
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.status().message().find("older"), std::string::npos);
  EXPECT_FALSE(tracker.Update(scan.View(std::nan(""))).ok());
  EXPECT_FALSE(tracker.Update(scan.View(0.5), std::nan("")).ok());
  EXPECT_EQ(tracker.counters().scans_rejected, 3U);
  const Result<TrailerTrack> next = tracker.Update(scan.View(0.4));
  ASSERT_TRUE(next.ok());
  EXPECT_TRUE(next->valid);
}

TEST(LidarTracker, CountersAndDebugViews) {
  LidarTracker tracker;
  std::vector<sim::Segment2> world = Box({0.9, 0.0}, 0.0);
  lidar_test::Append(world, Box({1.5, -0.4}, 0.0));
  Feed(tracker, Render(world, 1000), 3);
  EXPECT_EQ(tracker.counters().scans, 3U);
  EXPECT_EQ(tracker.counters().tracks_born, 2U);
  EXPECT_EQ(tracker.clusters().size(), 2U);
  EXPECT_EQ(tracker.tracks().size(), 2U);
  EXPECT_GT(tracker.counters().points_used, 3U * 40U);
  for (const Cluster& c : tracker.clusters()) {
    EXPECT_NE(c.track_id, 0U);
  }
  tracker.Reset();
  EXPECT_EQ(tracker.counters().scans, 0U);
  EXPECT_TRUE(tracker.tracks().empty());
  EXPECT_FALSE(tracker.target().valid);
}

}  // namespace
}  // namespace cyclops::perception
