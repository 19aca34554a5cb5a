#include "plant.hpp"

#include <cmath>
#include <numbers>

namespace cyclops::fw::sim {

Plant::Plant(const Config& config)
    : config_(config),
      metres_per_count_(std::numbers::pi_v<float> * config.wheel_diameter_m /
                        config.counts_per_rev) {}

float Plant::SteadySpeedMps(float pulse_us) const {
  const float v = (config_.motor_a_mps_per_us2 * pulse_us + config_.motor_b_mps_per_us) * pulse_us +
                  config_.motor_c_mps;
  return pulse_us <= config_.esc_neutral_us || v < 0.0f ? 0.0f : v;
}

void Plant::Advance(std::uint64_t now_us) {
  if (now_us <= now_us_) {
    return;
  }
  const double dt_s = static_cast<double>(now_us - now_us_) * 1e-6;
  const auto target = static_cast<double>(SteadySpeedMps(static_cast<float>(esc_.pulse_us)));
  const auto start_speed = static_cast<double>(speed_mps_);
  const double decay = std::exp(-dt_s / static_cast<double>(config_.lag_s));
  const double end_speed = target + (start_speed - target) * decay;
  // Distance is the exact integral of the lag response over the step.
  const double distance =
      target * dt_s + (start_speed - target) * static_cast<double>(config_.lag_s) * (1.0 - decay);
  const double step_per_count = static_cast<double>(metres_per_count_);
  const auto before = static_cast<std::int64_t>(std::floor(distance_m_ / step_per_count));
  distance_m_ += distance;
  const auto after = static_cast<std::int64_t>(std::floor(distance_m_ / step_per_count));
  if (after != before && distance > 0.0) {
    // The newest edge sits where the wheel crossed its last count boundary; interpolate its time
    // from the mean speed of the step.
    const double overshoot_m = distance_m_ - static_cast<double>(after) * step_per_count;
    const double mean_speed = distance / dt_s;
    const double back_s = overshoot_m / mean_speed;
    reading_.count = static_cast<std::int32_t>(after);
    reading_.last_edge_us = now_us - static_cast<std::uint64_t>(std::llround(back_s * 1e6));
  }
  speed_mps_ = static_cast<float>(end_speed);
  now_us_ = now_us;
}

}  // namespace cyclops::fw::sim
