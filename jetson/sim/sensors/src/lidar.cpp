#include "cyclops/sim/lidar.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace cyclops::sim {

LidarSimulator::LidarSimulator(const LidarConfig& config, std::uint64_t seed)
    : config_(config),
      beams_(static_cast<std::size_t>(std::lround(360.0 / config.resolution_deg))),
      beam_period_s_(1.0 / (config.rate_hz * static_cast<double>(beams_))),
      rng_(seed),
      noise_(config.range_bias_m, config.range_noise_m > 0.0 ? config.range_noise_m : 1e-12) {
  const double step_rad = 2.0 * std::numbers::pi / static_cast<double>(beams_);
  beam_directions_.reserve(beams_);
  for (std::size_t i = 0; i < beams_; ++i) {
    beam_directions_.push_back(UnitVector(static_cast<double>(i) * step_rad));
  }
}

double LidarSimulator::Cast(Vec2 origin, double heading_rad, std::span<const Segment2> world,
                            double* incidence_cos) {
  return CastAlong(origin, UnitVector(heading_rad), world, incidence_cos);
}

double LidarSimulator::CastAlong(Vec2 origin, Vec2 direction, std::span<const Segment2> world,
                                 double* incidence_cos) {
  const Vec2 d = direction;
  double best = std::numeric_limits<double>::infinity();
  for (const Segment2& s : world) {
    const Vec2 e = s.b - s.a;
    const double denom = d.Cross(e);
    if (std::fabs(denom) < 1e-12) {
      continue;  // parallel
    }
    const Vec2 w = s.a - origin;
    const double t = w.Cross(e) / denom;  // along the beam
    const double u = w.Cross(d) / denom;  // along the segment
    if (t > 0.0 && u >= 0.0 && u <= 1.0 && t < best) {
      best = t;
      if (incidence_cos != nullptr) {
        *incidence_cos = std::fabs(d.Cross(e)) / e.Norm();
      }
    }
  }
  return best;
}

std::span<const Segment2> LidarSimulator::InWedge(Vec2 origin, double first_rad, double last_rad,
                                                  std::span<const Segment2> world) {
  // Only a wedge under a quarter turn is narrow enough to be worth it (and convex).
  if (!(last_rad - first_rad < 0.5 * std::numbers::pi)) {
    return world;
  }
  const Vec2 first = UnitVector(first_rad);
  const Vec2 last = UnitVector(last_rad);
  const Vec2 middle = UnitVector(0.5 * (first_rad + last_rad));
  // A segment misses the wedge when both its ends lie beyond one of its sides, or behind it. A
  // micrometre of slack keeps a segment that a beam on a side grazes.
  constexpr double kSlackM = 1e-6;
  in_wedge_.clear();
  for (const Segment2& s : world) {
    const Vec2 a = s.a - origin;
    const Vec2 b = s.b - origin;
    const bool right_of_first = first.Cross(a) < -kSlackM && first.Cross(b) < -kSlackM;
    const bool left_of_last = last.Cross(a) > kSlackM && last.Cross(b) > kSlackM;
    const bool behind = middle.Dot(a) < -kSlackM && middle.Dot(b) < -kSlackM;
    if (!right_of_first && !left_of_last && !behind) {
      in_wedge_.push_back(s);
    }
  }
  return in_wedge_;
}

std::vector<LidarScan> LidarSimulator::Step(double time_s, double dt_s, const Pose2& sensor,
                                            std::span<const Segment2> world) {
  std::vector<LidarScan> done;
  const double step_rad = 2.0 * std::numbers::pi / static_cast<double>(beams_);
  // The beams due in this step sweep a narrow wedge: only the segments in it can be hit.
  std::uint64_t due = next_beam_;
  while (static_cast<double>(due) * beam_period_s_ < time_s + dt_s) {
    ++due;
  }
  if (due == next_beam_) {
    return done;
  }
  const auto heading_of = [&](std::uint64_t beam) {
    return sensor.heading_rad + static_cast<double>(beam % beams_) * step_rad;
  };
  const std::uint64_t last_beam = due - 1;
  const std::span<const Segment2> seen =
      next_beam_ / beams_ == last_beam / beams_
          ? InWedge(sensor.position, heading_of(next_beam_), heading_of(last_beam), world)
          : world;
  const double grazing_cos = std::cos(config_.grazing_limit_deg * std::numbers::pi / 180.0);
  const auto nan = std::numeric_limits<float>::quiet_NaN();
  const Vec2 axis = UnitVector(sensor.heading_rad);
  // Beams fire at fixed times from t = 0: beam n at n * beam_period.
  while (next_beam_ < due) {
    const std::size_t index = next_beam_ % beams_;
    if (index == 0) {
      current_ = LidarScan{};
      current_.start_time_s = static_cast<double>(next_beam_) * beam_period_s_;
      current_.angle_step_rad = step_rad;
      current_.ranges_m.assign(beams_, nan);
      current_.true_ranges_m.assign(beams_, nan);
    }
    double incidence = 1.0;
    const Vec2 beam = beam_directions_[index];
    const double t = CastAlong(
        sensor.position,
        {axis.x_m * beam.x_m - axis.y_m * beam.y_m, axis.y_m * beam.x_m + axis.x_m * beam.y_m},
        seen, &incidence);
    if (t >= config_.min_range_m && t <= config_.max_range_m) {
      current_.true_ranges_m[index] = static_cast<float>(t);
      const bool grazing = incidence < grazing_cos && uniform_(rng_) >= config_.grazing_return;
      const bool dropped = config_.dropout > 0.0 && uniform_(rng_) < config_.dropout;
      const double measured = t + noise_(rng_);
      if (!grazing && !dropped && measured >= config_.min_range_m) {
        current_.ranges_m[index] = static_cast<float>(measured);
      }
    }
    ++next_beam_;
    if (next_beam_ % beams_ == 0) {
      done.push_back(std::move(current_));
    }
  }
  return done;
}

}  // namespace cyclops::sim
