#pragma once

// A single-plane spinning lidar like the RPLidar A3: beams swept counter-clockwise at a fixed
// angular step, each fired at its own moment of the rotation (so a moving truck sees a skewed
// scan, as the real one does), ray-cast against segments (vehicle bodies, walls), with range
// noise and bias, minimum and maximum range, and dropouts at grazing incidence.

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "cyclops/common/geometry.hpp"

namespace cyclops::sim {

struct LidarConfig {
  double rate_hz = 10.0;
  double resolution_deg = 0.36;  // 0.225 in the A3's 16 kHz modes
  double min_range_m = 0.2;
  double max_range_m = 25.0;
  double range_noise_m = 0.01;  // one sigma
  double range_bias_m = 0.0;
  // Beams hitting a surface this far from perpendicular (or more) return with probability
  // `grazing_return`; 90 degrees disables it.
  double grazing_limit_deg = 80.0;
  double grazing_return = 0.5;
  double dropout = 0.0;  // probability that any beam returns nothing
};

struct Segment2 {
  Vec2 a;
  Vec2 b;
};

struct LidarScan {
  double start_time_s = 0.0;
  double angle_step_rad = 0.0;
  // Beam i points at i * angle_step (sensor frame, counter-clockwise from forward); its range,
  // or NaN when nothing returned.
  std::vector<float> ranges_m;
  // Noise-free ranges to what each beam hit (NaN for nothing within range): ground truth.
  std::vector<float> true_ranges_m;
};

class LidarSimulator {
 public:
  LidarSimulator(const LidarConfig& config, std::uint64_t seed);

  const LidarConfig& config() const { return config_; }
  std::size_t beams_per_scan() const { return beams_; }

  // Fires the beams due in [time_s, time_s + dt_s) from `sensor` (pose of the sensor frame)
  // against `world`. Returns the scans completed in the step (usually none, or one).
  std::vector<LidarScan> Step(double time_s, double dt_s, const Pose2& sensor,
                              std::span<const Segment2> world);

  // One beam, without noise: the distance to the nearest segment along `heading` from
  // `origin`, and the cosine of the incidence angle; infinity if nothing is hit.
  static double Cast(Vec2 origin, double heading_rad, std::span<const Segment2> world,
                     double* incidence_cos = nullptr);
  // The same along a unit vector.
  static double CastAlong(Vec2 origin, Vec2 direction, std::span<const Segment2> world,
                          double* incidence_cos = nullptr);

 private:
  // The segments of `world` that a beam between first_rad and last_rad (counter-clockwise) from
  // `origin` may hit: all of them for a wide wedge. Kept in their order, so that a beam finds
  // what it finds among all of them.
  std::span<const Segment2> InWedge(Vec2 origin, double first_rad, double last_rad,
                                    std::span<const Segment2> world);

  LidarConfig config_;
  std::size_t beams_;
  double beam_period_s_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::uint64_t next_beam_ = 0;  // beams fired since start
  LidarScan current_;
  std::vector<Segment2> in_wedge_;  // scratch for InWedge
  // Each beam's direction in the sensor frame: a step turns them by the sensor's heading, one
  // sine and cosine a step instead of one a beam.
  std::vector<Vec2> beam_directions_;
};

}  // namespace cyclops::sim
