// The tracker on real scans: 150 scans of obstacle_detector's demo recording (Hokuyo
// URG-04LX, 240 degrees, 726 beams, a mostly static room with small objects). With the
// sector opened to the whole scan and the lane gate off, every object is tracked; the static
// ones must be held by one track each, steadily. Prints the counts.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cyclops/perception/lidar_tracker.hpp"

namespace cyclops::perception {
namespace {

struct CsvScan {
  double t_s = 0.0;
  double angle_min_rad = 0.0;
  double increment_rad = 0.0;
  double min_range_m = 0.0;
  double max_range_m = 0.0;
  std::vector<float> ranges_m;
};

double ToDouble(const std::string& field) {
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  EXPECT_NE(end, field.c_str()) << "not a number: " << field;
  return v;
}

// t_rel_s,frame_id,angle_min,angle_increment,range_min,range_max,n,r_0..r_{n-1}
std::vector<CsvScan> ReadScans(const std::filesystem::path& path) {
  std::vector<CsvScan> scans;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    std::stringstream ss(line);
    std::vector<std::string> fields;
    std::string field;
    while (std::getline(ss, field, ',')) {
      fields.push_back(field);
    }
    if (fields.size() < 7) {
      ADD_FAILURE() << "short line in " << path;
      continue;
    }
    CsvScan s;
    s.t_s = ToDouble(fields[0]);
    s.angle_min_rad = ToDouble(fields[2]);
    s.increment_rad = ToDouble(fields[3]);
    s.min_range_m = ToDouble(fields[4]);
    s.max_range_m = ToDouble(fields[5]);
    const auto n = static_cast<std::size_t>(ToDouble(fields[6]));
    EXPECT_EQ(fields.size(), 7 + n);
    for (std::size_t i = 7; i < fields.size(); ++i) {
      // strtod reads "inf" and "nan"; the tracker skips both.
      s.ranges_m.push_back(static_cast<float>(ToDouble(fields[i])));
    }
    scans.push_back(std::move(s));
  }
  return scans;
}

struct Lifetime {
  int scans = 0;
  double sum_x = 0.0, sum_y = 0.0, sum_xx = 0.0, sum_yy = 0.0;
  double Sigma() const {
    const double n = scans;
    const double vx = sum_xx / n - (sum_x / n) * (sum_x / n);
    const double vy = sum_yy / n - (sum_y / n) * (sum_y / n);
    return std::sqrt(std::max(vx, 0.0) + std::max(vy, 0.0));
  }
};

TEST(RealData, StaticObjectsHoldSteadyTracks) {
  const std::filesystem::path path = std::filesystem::path(CYCLOPS_SHARED_DATA) / "lidar" /
                                     "obstacle_detector_demo" / "front_scan_first150.csv";
  if (!std::filesystem::exists(path)) {
    GTEST_SKIP() << "no recording at " << path << " (set CYCLOPS_SHARED_DATA)";
  }
  const std::vector<CsvScan> scans = ReadScans(path);
  ASSERT_EQ(scans.size(), 150U);
  ASSERT_EQ(scans[0].ranges_m.size(), 726U);

  LidarTrackerParams params;
  params.sector_half_angle_rad = std::numbers::pi;
  params.lane_gate = false;
  params.min_gap_m = -10.0;
  params.max_gap_m = 10.0;
  LidarTracker tracker(params);

  std::map<std::uint32_t, Lifetime> lifetimes;
  double points_sum = 0.0;
  double clusters_sum = 0.0;
  for (const CsvScan& s : scans) {
    const ScanView view{s.t_s,      s.angle_min_rad, s.increment_rad,
                        s.ranges_m, s.min_range_m,   s.max_range_m};
    const Result<TrailerTrack> r = tracker.Update(view);
    ASSERT_TRUE(r.ok()) << r.status().message();
    points_sum += static_cast<double>(tracker.points().size());
    clusters_sum += static_cast<double>(tracker.clusters().size());
    for (const TrackedObject& t : tracker.tracks()) {
      ASSERT_TRUE(std::isfinite(t.gap_m) && std::isfinite(t.lateral_m));
      if (!t.confirmed || t.points == 0) {
        continue;
      }
      Lifetime& l = lifetimes[t.id];
      ++l.scans;
      l.sum_x += t.gap_m;
      l.sum_y += t.lateral_m;
      l.sum_xx += t.gap_m * t.gap_m;
      l.sum_yy += t.lateral_m * t.lateral_m;
    }
  }
  const auto n_scans = static_cast<int>(scans.size());
  int stable = 0;
  double worst_sigma_m = 0.0;
  for (const auto& [id, l] : lifetimes) {
    if (10 * l.scans >= 9 * n_scans) {
      ++stable;
      worst_sigma_m = std::max(worst_sigma_m, l.Sigma());
      EXPECT_LT(l.Sigma(), 0.02) << "track " << id;
      std::printf("  stable track %u at (%.3f, %.3f) m: measured in %d scans, sigma %.1f mm\n", id,
                  l.sum_x / l.scans, l.sum_y / l.scans, l.scans, 1000.0 * l.Sigma());
    }
  }
  const LidarTrackerCounters& c = tracker.counters();
  std::printf("\nreal scans (obstacle_detector demo, Hokuyo URG-04LX, 150 scans, 240 deg):\n");
  std::printf("  mean points used per scan %.1f, mean clusters per scan %.1f\n",
              points_sum / n_scans, clusters_sum / n_scans);
  std::printf("  tracks born %llu, confirmed %llu, dropped %llu\n",
              static_cast<unsigned long long>(c.tracks_born),
              static_cast<unsigned long long>(c.tracks_confirmed),
              static_cast<unsigned long long>(c.tracks_dropped));
  std::printf(
      "  stable tracks (measured in >= 90%% of the scans): %d, worst position sigma %.1f mm\n",
      stable, 1000.0 * worst_sigma_m);
  EXPECT_EQ(c.scans, 150U);
  EXPECT_EQ(c.scans_rejected, 0U);
  EXPECT_GE(stable, 5);
}

}  // namespace
}  // namespace cyclops::perception
