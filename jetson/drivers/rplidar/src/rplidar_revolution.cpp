#include "cyclops/drivers/rplidar_revolution.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cyclops::drivers {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDegToRad = std::numbers::pi / 180.0;
// A revolution of the A3 holds at most 16,000 measurements (16 kHz at its slowest useful 1 Hz):
// more means the boundaries are gone, and the revolution is dropped rather than grown forever.
constexpr std::size_t kMaxMeasurements = 1U << 16U;
// A beam takes the nearest sample this far (in spacings) from it: a full spacing would fill a
// single lost sample from its neighbour, half a spacing leaves holes wherever the samples are
// not perfectly even.
constexpr double kNearestLimitSpacings = 0.75;

}  // namespace

Status Validate(const RevolutionGrid& grid) {
  auto bad = [](const char* what) { return Status(StatusCode::kInvalidArgument, what); };
  if (!std::isfinite(grid.angle_min_rad)) {
    return bad("angle_min_rad: not finite");
  }
  if (!std::isfinite(grid.angle_increment_rad) || grid.angle_increment_rad <= 0.0 ||
      grid.angle_increment_rad > 10.0 * kDegToRad) {
    return bad("angle_increment_rad: must be in (0, 10 degrees]");
  }
  if (!std::isfinite(grid.mounting_yaw_rad)) {
    return bad("mounting_yaw_rad: not finite");
  }
  if (!std::isfinite(grid.min_range_m) || !std::isfinite(grid.max_range_m) ||
      grid.min_range_m < 0.0 || grid.min_range_m >= grid.max_range_m) {
    return bad("min_range_m, max_range_m: need 0 <= min < max");
  }
  return Status::Ok();
}

std::size_t BeamCount(const RevolutionGrid& grid) {
  return static_cast<std::size_t>(std::lround(kTwoPi / grid.angle_increment_rad));
}

double RobotAngleRad(const RevolutionGrid& grid, double device_angle_deg) {
  // Clockwise on the device is negative in the robot's frame.
  const double robot_rad = grid.mounting_yaw_rad - device_angle_deg * kDegToRad;
  double offset = std::fmod(robot_rad - grid.angle_min_rad, kTwoPi);
  if (offset < 0.0) {
    offset += kTwoPi;
  }
  if (offset >= kTwoPi) {
    offset = 0.0;
  }
  return grid.angle_min_rad + offset;
}

std::vector<float> Resample(std::vector<GridSample>& samples, const RevolutionGrid& grid) {
  const std::size_t beams = BeamCount(grid);
  std::vector<float> ranges(beams, std::numeric_limits<float>::quiet_NaN());
  const std::size_t n = samples.size();
  if (n == 0) {
    return ranges;
  }
  std::stable_sort(samples.begin(), samples.end(), [](const GridSample& a, const GridSample& b) {
    return a.angle_rad < b.angle_rad;
  });
  const double spacing_rad = kTwoPi / static_cast<double>(n);
  const double limit_rad = kNearestLimitSpacings * std::max(grid.angle_increment_rad, spacing_rad);
  // The samples around the circle: the last one is also just below the first, the first also
  // just past the last.
  auto angle_at = [&](std::ptrdiff_t k) {
    if (k < 0) {
      return samples[n - 1].angle_rad - kTwoPi;
    }
    if (static_cast<std::size_t>(k) >= n) {
      return samples[0].angle_rad + kTwoPi;
    }
    return samples[static_cast<std::size_t>(k)].angle_rad;
  };
  auto range_at = [&](std::ptrdiff_t k) {
    return samples[static_cast<std::size_t>((k + static_cast<std::ptrdiff_t>(n)) %
                                            static_cast<std::ptrdiff_t>(n))]
        .range_m;
  };
  std::ptrdiff_t left = -1;  // the last sample at or below the beam
  for (std::size_t i = 0; i < beams; ++i) {
    const double beam_rad = grid.angle_min_rad + static_cast<double>(i) * grid.angle_increment_rad;
    while (left + 1 < static_cast<std::ptrdiff_t>(n) && angle_at(left + 1) <= beam_rad) {
      ++left;
    }
    const double to_left = beam_rad - angle_at(left);
    const double to_right = angle_at(left + 1) - beam_rad;
    const bool use_left = to_left <= to_right;
    if ((use_left ? to_left : to_right) <= limit_rad) {
      ranges[i] = range_at(use_left ? left : left + 1);
    }
  }
  return ranges;
}

std::optional<RplidarRevolution> RevolutionAssembler::Add(const rplidar::Measurement& m,
                                                          TimePoint stamp) {
  std::optional<RplidarRevolution> done;
  if (m.new_revolution) {
    if (started_ && !samples_.empty()) {
      RplidarRevolution r;
      r.stamp = stamp;
      r.angle_min_rad = grid_.angle_min_rad;
      r.angle_increment_rad = grid_.angle_increment_rad;
      r.measurements = samples_.size();
      r.returns = returns_;
      r.ranges_m = Resample(samples_, grid_);
      done = std::move(r);
    }
    samples_.clear();
    returns_ = 0;
    started_ = true;
  }
  if (!started_) {
    return done;
  }
  if (samples_.size() >= kMaxMeasurements) {
    Reset();
    return done;
  }
  const double range_m = m.distance_mm / 1000.0;
  const bool valid = m.quality > 0 && m.distance_mm > 0.0 && range_m >= grid_.min_range_m &&
                     range_m <= grid_.max_range_m;
  returns_ += valid ? 1 : 0;
  samples_.push_back(
      {RobotAngleRad(grid_, m.angle_deg),
       valid ? static_cast<float>(range_m) : std::numeric_limits<float>::quiet_NaN()});
  return done;
}

void RevolutionAssembler::Reset() {
  samples_.clear();
  returns_ = 0;
  started_ = false;
}

}  // namespace cyclops::drivers
