#include "cyclops/sim/lidar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

namespace cyclops::sim {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<LidarScan> RunFor(LidarSimulator& lidar, double seconds, const Pose2& pose,
                              const std::vector<Segment2>& world) {
  std::vector<LidarScan> scans;
  for (int i = 0; i < static_cast<int>(seconds * 1000.0 + 0.5); ++i) {
    for (LidarScan& s : lidar.Step(i * 1e-3, 1e-3, pose, world)) {
      scans.push_back(std::move(s));
    }
  }
  return scans;
}

TEST(Lidar, SweepsTheA3sBeamsAtTenHertz) {
  LidarSimulator lidar({}, 1);
  const auto scans = RunFor(lidar, 1.0, {}, {});
  ASSERT_EQ(scans.size(), 10u);
  EXPECT_EQ(scans[0].ranges_m.size(), 1000u);  // 0.36 degrees
  EXPECT_NEAR(scans[3].start_time_s, 0.3, 1e-9);
  EXPECT_TRUE(std::isnan(scans[0].ranges_m[0]));  // nothing to hit
}

TEST(Lidar, RangesAFaceAheadWithinTheConfiguredNoise) {
  LidarConfig config;
  config.range_noise_m = 0.01;
  config.range_bias_m = 0.005;
  LidarSimulator lidar(config, 7);
  // A 0.174 m trailer rear face, 0.8 m ahead, square to the beam.
  const std::vector<Segment2> world = {{{0.8, -0.087}, {0.8, 0.087}}};
  const auto scans = RunFor(lidar, 20.0, {}, world);
  double sum = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  for (const LidarScan& s : scans) {
    const float r = s.ranges_m[0];
    EXPECT_FLOAT_EQ(s.true_ranges_m[0], 0.8f);
    if (!std::isnan(r)) {
      sum += static_cast<double>(r);
      sum_sq += static_cast<double>(r) * static_cast<double>(r);
      ++n;
    }
  }
  ASSERT_EQ(n, 200);
  const double mean = sum / n;
  const double sigma = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 0.805, 0.003);
  EXPECT_NEAR(sigma, 0.01, 0.002);
}

TEST(Lidar, TheFaceSpansTheBeamsItsWidthAndDistanceAllow) {
  LidarConfig config;
  config.range_noise_m = 0.0;
  LidarSimulator lidar(config, 1);
  const std::vector<Segment2> world = {{{0.8, -0.087}, {0.8, 0.087}}};
  const LidarScan scan = RunFor(lidar, 0.1, {}, world).front();
  int hits = 0;
  for (const float r : scan.ranges_m) {
    hits += std::isnan(r) ? 0 : 1;
  }
  // atan(0.087 / 0.8) each side at 0.36 degrees: about 35 beams.
  EXPECT_NEAR(hits, 2.0 * std::atan(0.087 / 0.8) * 180.0 / kPi / 0.36, 1.5);
}

TEST(Lidar, KeepsToItsMinimumAndMaximumRange) {
  LidarConfig config;
  config.range_noise_m = 0.0;
  LidarSimulator lidar(config, 1);
  const std::vector<Segment2> world = {{{0.1, -1}, {0.1, 1}}, {{-30, -1}, {-30, 1}}};
  const LidarScan scan = RunFor(lidar, 0.1, {}, world).front();
  EXPECT_TRUE(std::isnan(scan.ranges_m[0]));    // 0.1 m: closer than 0.2 m
  EXPECT_TRUE(std::isnan(scan.ranges_m[500]));  // 30 m: beyond 25 m
}

TEST(Lidar, AMovingTruckSeesASkewedScan) {
  LidarConfig config;
  config.range_noise_m = 0.0;
  LidarSimulator lidar(config, 1);
  // A ring of walls; the sensor drives +x at 1 m/s during the 100 ms rotation.
  std::vector<Segment2> world;
  for (int k = 0; k < 64; ++k) {
    const double a0 = 2 * kPi * k / 64;
    const double a1 = 2 * kPi * (k + 1) / 64;
    world.push_back({{5 * std::cos(a0), 5 * std::sin(a0)}, {5 * std::cos(a1), 5 * std::sin(a1)}});
  }
  std::vector<LidarScan> scans;
  for (int i = 0; i < 100; ++i) {
    const Pose2 pose{{i * 1e-3, 0.0}, 0.0};
    for (LidarScan& s : lidar.Step(i * 1e-3, 1e-3, pose, world)) {
      scans.push_back(std::move(s));
    }
  }
  ASSERT_EQ(scans.size(), 1u);
  // The forward beam fired at t = 0 from x = 0; the backward beam at t = 50 ms from x = 0.05.
  const double r_forward = static_cast<double>(scans[0].ranges_m[0]);
  const double r_backward = static_cast<double>(scans[0].ranges_m[500]);
  EXPECT_NEAR(r_forward, 5.0, 1e-6);
  EXPECT_NEAR(r_backward, 5.05, 1e-6);
}

// Each beam sees what it would among every segment, whatever the step that fires it: a beam
// is cast only against the segments in its step's wedge, and those must be all it can hit.
TEST(Lidar, EachBeamRangesTheNearestOfAllSegments) {
  // Boxes all round, near and far, some straddling the sensor's forward axis (where a scan
  // wraps), one the sensor stands in.
  std::vector<Segment2> world;
  const auto box = [&](Vec2 c, double half) {
    const Vec2 p[4] = {{c.x_m - half, c.y_m - half},
                       {c.x_m + half, c.y_m - half},
                       {c.x_m + half, c.y_m + half},
                       {c.x_m - half, c.y_m + half}};
    for (int k = 0; k < 4; ++k) {
      world.push_back({p[k], p[(k + 1) % 4]});
    }
  };
  for (int k = 0; k < 24; ++k) {
    const double a = 2.0 * kPi * k / 24.0;
    box({(1.0 + 0.4 * (k % 5)) * std::cos(a), (1.0 + 0.4 * (k % 5)) * std::sin(a)}, 0.1);
  }
  box({0.5, 0.0}, 0.05);
  box({0.0, 0.0}, 3.0);
  const Pose2 pose{{0.02, -0.01}, 0.3};
  LidarConfig quiet;
  quiet.range_noise_m = 0.0;
  for (const double dt_s : {1e-3, 0.013, 0.25}) {
    LidarSimulator lidar(quiet, 1);
    std::vector<LidarScan> scans;
    for (int i = 0; i * dt_s < 0.35; ++i) {
      for (LidarScan& s : lidar.Step(i * dt_s, dt_s, pose, world)) {
        scans.push_back(std::move(s));
      }
    }
    ASSERT_GE(scans.size(), 3u) << dt_s;
    for (const LidarScan& scan : scans) {
      int hits = 0;
      for (std::size_t i = 0; i < scan.true_ranges_m.size(); ++i) {
        const double t = LidarSimulator::Cast(
            pose.position, pose.heading_rad + static_cast<double>(i) * scan.angle_step_rad, world);
        const float expected = t <= quiet.max_range_m ? static_cast<float>(t) : std::nanf("");
        EXPECT_TRUE(std::memcmp(&expected, &scan.true_ranges_m[i], sizeof(float)) == 0)
            << "beam " << i << " at dt " << dt_s;
        hits += std::isnan(expected) ? 0 : 1;
      }
      EXPECT_EQ(hits, static_cast<int>(scan.true_ranges_m.size()));  // the enclosing box
    }
  }
}

TEST(Lidar, TheSameSeedGivesTheSameScan) {
  const std::vector<Segment2> world = {{{1.0, -1.0}, {1.0, 1.0}}};
  LidarSimulator a({}, 99);
  LidarSimulator b({}, 99);
  const auto ra = RunFor(a, 0.1, {}, world).front().ranges_m;
  const auto rb = RunFor(b, 0.1, {}, world).front().ranges_m;
  ASSERT_EQ(ra.size(), rb.size());
  EXPECT_EQ(std::memcmp(ra.data(), rb.data(), ra.size() * sizeof(float)), 0);  // NaNs included
}

}  // namespace
}  // namespace cyclops::sim
