// The acceptance figure: against the simulator's RPLidar-like scanner (1 cm range
// noise), the per-scan gap to a 0.174 m trailer face straight ahead has |bias| < 5 mm and
// sigma < 5 mm from 0.3 to 2.0 m. Prints the table.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "cyclops/perception/lidar_tracker.hpp"
#include "cyclops/sim/lidar.hpp"
#include "scan_fixture.hpp"

namespace cyclops::perception {
namespace {

struct Stats {
  double bias_m = 0.0;
  double sigma_m = 0.0;
  int samples = 0;
};

struct Accumulator {
  double sum = 0.0;
  double sum2 = 0.0;
  int n = 0;
  void Add(double error_m) {
    sum += error_m;
    sum2 += error_m * error_m;
    ++n;
  }
  Stats Get() const {
    Stats s;
    s.samples = n;
    if (n > 1) {
      s.bias_m = sum / n;
      s.sigma_m = std::sqrt(std::max((sum2 - sum * sum / n) / (n - 1), 0.0));
    }
    return s;
  }
};

struct GapResult {
  Stats tracked;  // the tracker's output
  Stats raw;      // the face fit of the scan alone
};

GapResult Measure(double gap_m, double resolution_deg, int seeds, int scans_per_seed) {
  sim::LidarConfig config;
  config.resolution_deg = resolution_deg;
  const std::vector<sim::Segment2> world = lidar_test::Box({gap_m, 0.0}, 0.0);
  Accumulator tracked;
  Accumulator raw;
  for (int seed = 0; seed < seeds; ++seed) {
    sim::LidarSimulator lidar(config, static_cast<std::uint64_t>(1000 * gap_m) * 7919U +
                                          static_cast<std::uint64_t>(seed));
    LidarTracker tracker;
    const double period_s = 1.0 / config.rate_hz;
    for (int k = 0; k < scans_per_seed; ++k) {
      for (const sim::LidarScan& scan : lidar.Step(k * period_s, period_s, Pose2{}, world)) {
        const ScanView view{scan.start_time_s,   0.0,
                            scan.angle_step_rad, scan.ranges_m,
                            config.min_range_m,  config.max_range_m};
        const Result<TrailerTrack> t = tracker.Update(view);
        EXPECT_TRUE(t.ok());
        if (!t.ok() || !t->valid) {
          continue;
        }
        tracked.Add(t->gap_m - gap_m);
        for (const Cluster& c : tracker.clusters()) {
          if (c.track_id == t->track_id) {
            raw.Add(c.face_centre.x_m - gap_m);
          }
        }
      }
    }
  }
  return {tracked.Get(), raw.Get()};
}

TEST(SimAccuracy, GapBiasAndSigmaBelow5mm) {
  const std::vector<double> gaps = {0.3, 0.5, 0.7, 0.9, 1.1, 1.3, 1.5, 1.7, 1.9, 2.0};
  for (const double resolution_deg : {0.36, 0.225}) {
    std::printf(
        "\nsimulated RPLidar, %.3f deg, 10 Hz, range noise 0.010 m (1 sigma); "
        "20 seeds x 25 scans per gap\n",
        resolution_deg);
    std::printf("  gap_m  samples  bias_mm  sigma_mm  | raw face fit: bias_mm  sigma_mm\n");
    for (const double gap_m : gaps) {
      const GapResult r = Measure(gap_m, resolution_deg, 20, 25);
      std::printf("  %5.2f  %7d  %7.2f  %8.2f  |               %7.2f  %8.2f\n", gap_m,
                  r.tracked.samples, 1000.0 * r.tracked.bias_m, 1000.0 * r.tracked.sigma_m,
                  1000.0 * r.raw.bias_m, 1000.0 * r.raw.sigma_m);
      EXPECT_GT(r.tracked.samples, 400) << gap_m;
      EXPECT_LT(std::fabs(r.tracked.bias_m), 0.005) << gap_m << " m at " << resolution_deg;
      EXPECT_LT(r.tracked.sigma_m, 0.005) << gap_m << " m at " << resolution_deg;
      EXPECT_LT(std::fabs(r.raw.bias_m), 0.005) << gap_m;
      EXPECT_LT(r.raw.sigma_m, 0.005) << gap_m;
    }
  }
}

TEST(SimAccuracy, TrailerInACurveKeepsTheRearFace) {
  // Ahead on a left curve, displaced and turned left so its side shows: the gap and lateral
  // offset stay the rear face centre's under noise (a cluster centre would be ~0.1 m off).
  sim::LidarConfig config;
  config.resolution_deg = 0.225;
  const double period_s = 1.0 / config.rate_hz;
  for (const double yaw_deg : {20.0, 35.0}) {
    const Vec2 rear{0.8, 0.12};
    const std::vector<sim::Segment2> world =
        lidar_test::Box(rear, yaw_deg * lidar_test::kDeg, lidar_test::kTrailerWidthM, 0.6);
    Accumulator gap;
    Accumulator lateral;
    for (int seed = 0; seed < 10; ++seed) {
      sim::LidarSimulator lidar(config, 77U + static_cast<std::uint64_t>(seed));
      LidarTracker tracker;
      for (int k = 0; k < 25; ++k) {
        for (const sim::LidarScan& scan : lidar.Step(k * period_s, period_s, Pose2{}, world)) {
          const Result<TrailerTrack> t = tracker.Update(
              {scan.start_time_s, 0.0, scan.angle_step_rad, scan.ranges_m, 0.2, 25.0});
          if (t.ok() && t->valid) {
            gap.Add(t->gap_m - rear.x_m);
            lateral.Add(t->lateral_m - rear.y_m);
          }
        }
      }
    }
    const Stats g = gap.Get();
    const Stats l = lateral.Get();
    std::printf(
        "curve, trailer yawed %.0f deg at (0.80, 0.12): gap bias %.2f mm sigma %.2f mm, "
        "lateral bias %.2f mm sigma %.2f mm (%d scans)\n",
        yaw_deg, 1000.0 * g.bias_m, 1000.0 * g.sigma_m, 1000.0 * l.bias_m, 1000.0 * l.sigma_m,
        g.samples);
    EXPECT_GT(g.samples, 200);
    EXPECT_LT(std::fabs(g.bias_m), 0.005) << yaw_deg;
    EXPECT_LT(g.sigma_m, 0.005) << yaw_deg;
    EXPECT_LT(std::fabs(l.bias_m), 0.01) << yaw_deg;
    EXPECT_LT(l.sigma_m, 0.01) << yaw_deg;
  }
}

}  // namespace
}  // namespace cyclops::perception
