#pragma once

// Test scenes: boxes and walls as segments, rendered into ranges by the simulator's
// noise-free ray caster (or its full scanner where noise matters).

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "cyclops/interfaces/truck_geometry.hpp"
#include "cyclops/perception/lidar_types.hpp"
#include "cyclops/sim/lidar.hpp"

namespace cyclops::perception::lidar_test {

inline const double kTrailerWidthM = TruckGeometry{}.trailer_width_m;
inline constexpr double kDeg = std::numbers::pi / 180.0;

// A trailer body seen from behind: the rear face centred at `rear_centre`, the body extending
// `length_m` forward along `heading_rad`.
inline std::vector<sim::Segment2> Box(Vec2 rear_centre, double heading_rad,
                                      double width_m = kTrailerWidthM, double length_m = 0.5) {
  const Vec2 fwd = UnitVector(heading_rad);
  const Vec2 left = LeftNormal(heading_rad);
  const Vec2 rl = rear_centre + (0.5 * width_m) * left;
  const Vec2 rr = rear_centre - (0.5 * width_m) * left;
  const Vec2 fl = rl + length_m * fwd;
  const Vec2 fr = rr + length_m * fwd;
  return {{rr, rl}, {rl, fl}, {fl, fr}, {fr, rr}};
}

inline void Append(std::vector<sim::Segment2>& world, const std::vector<sim::Segment2>& more) {
  world.insert(world.end(), more.begin(), more.end());
}

struct SyntheticScan {
  std::vector<float> ranges_m;
  double angle_min_rad = 0.0;
  double increment_rad = 0.0;
  double min_range_m = 0.05;
  double max_range_m = 12.0;

  ScanView View(double stamp_s) const {
    return {stamp_s, angle_min_rad, increment_rad, ranges_m, min_range_m, max_range_m};
  }
};

// A full turn of `beams` starting at angle_min (sensor frame) from a sensor at `sensor`.
inline SyntheticScan Render(const std::vector<sim::Segment2>& world, int beams,
                            const Pose2& sensor = {}, double angle_min_rad = 0.0) {
  SyntheticScan scan;
  scan.angle_min_rad = angle_min_rad;
  scan.increment_rad = 2.0 * std::numbers::pi / beams;
  scan.ranges_m.resize(static_cast<std::size_t>(beams));
  for (int i = 0; i < beams; ++i) {
    const double a = sensor.heading_rad + angle_min_rad + i * scan.increment_rad;
    const double r = sim::LidarSimulator::Cast(sensor.position, a, world);
    scan.ranges_m[static_cast<std::size_t>(i)] =
        r <= scan.max_range_m ? static_cast<float>(r) : std::numeric_limits<float>::quiet_NaN();
  }
  return scan;
}

inline SyntheticScan Empty(int beams) {
  SyntheticScan scan;
  scan.increment_rad = 2.0 * std::numbers::pi / beams;
  scan.ranges_m.assign(static_cast<std::size_t>(beams), std::numeric_limits<float>::quiet_NaN());
  return scan;
}

}  // namespace cyclops::perception::lidar_test
