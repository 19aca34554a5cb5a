#include "plant.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cyclops::fw::sim {

Plant::Config Plant::Defaults(float motor_a_mps_per_us2, float motor_b_mps_per_us,
                              float motor_c_mps) {
  Config c{};
  c.motor_a_mps_per_us2 = motor_a_mps_per_us2;
  c.motor_b_mps_per_us = motor_b_mps_per_us;
  c.motor_c_mps = motor_c_mps;
  c.esc_neutral_us = 1500.0f;
  c.drive_lag_s = 0.25f;
  c.coast_lag_s = 0.8f;
  c.counts_per_rev = 60.0f;
  c.wheel_diameter_m = 0.085f;
  c.servo_center_us = 1480.0f;
  c.servo_us_per_rad = 12.0f * 180.0f / std::numbers::pi_v<float>;
  c.servo_lag_s = 0.04f;
  c.servo_rate_rad_per_s = 6.0f;  // a 0.17 s/60 deg hobby servo
  c.steering_limit_rad = 0.5f;
  return c;
}

Plant::Plant(const Config& config)
    : config_(config),
      esc_(static_cast<std::uint16_t>(config.esc_neutral_us)),
      servo_(static_cast<std::uint16_t>(config.servo_center_us)),
      metres_per_count_(std::numbers::pi * static_cast<double>(config.wheel_diameter_m) /
                        static_cast<double>(config.counts_per_rev)) {}

float Plant::SteadySpeedMps(float pulse_us) const {
  const float v = (config_.motor_a_mps_per_us2 * pulse_us + config_.motor_b_mps_per_us) * pulse_us +
                  config_.motor_c_mps;
  return pulse_us <= config_.esc_neutral_us || v < 0.0f ? 0.0f : v;
}

void Plant::AdvanceSteering(double dt_s) {
  const double commanded = std::clamp(
      (static_cast<double>(servo_.pulse_us) - static_cast<double>(config_.servo_center_us)) /
          static_cast<double>(config_.servo_us_per_rad),
      -static_cast<double>(config_.steering_limit_rad),
      static_cast<double>(config_.steering_limit_rad));
  const double lag_rate = (commanded - static_cast<double>(steering_rad_)) /
                          std::max(static_cast<double>(config_.servo_lag_s), dt_s);
  const double max_rate = static_cast<double>(config_.servo_rate_rad_per_s);
  steering_rad_ += static_cast<float>(std::clamp(lag_rate, -max_rate, max_rate) * dt_s);
}

void Plant::Advance(std::uint64_t now_us) {
  if (now_us <= now_us_) {
    return;
  }
  const double dt_s = static_cast<double>(now_us - now_us_) * 1e-6;
  AdvanceSteering(dt_s);
  const auto target = static_cast<double>(SteadySpeedMps());
  const auto start_speed = static_cast<double>(speed_mps_);
  const double lag_s =
      static_cast<double>(target >= start_speed ? config_.drive_lag_s : config_.coast_lag_s);
  const double decay = std::exp(-dt_s / lag_s);
  const double end_speed = target + (start_speed - target) * decay;
  // Distance is the exact integral of the lag response over the step; the encoder's wheel
  // rolls 1/cos(steering) farther than the rear axle.
  const double distance = target * dt_s + (start_speed - target) * lag_s * (1.0 - decay);
  const double wheel_distance = distance / std::cos(static_cast<double>(steering_rad_));
  const auto before = static_cast<std::int64_t>(std::floor(wheel_distance_m_ / metres_per_count_));
  wheel_distance_m_ += wheel_distance;
  const auto after = static_cast<std::int64_t>(std::floor(wheel_distance_m_ / metres_per_count_));
  if (after != before && wheel_distance > 0.0) {
    // The newest edge sits where the wheel crossed its last count boundary; interpolate its time
    // from the mean speed of the step.
    const double overshoot_m = wheel_distance_m_ - static_cast<double>(after) * metres_per_count_;
    const double back_s = overshoot_m / (wheel_distance / dt_s);
    reading_.count = static_cast<std::int32_t>(after);
    reading_.last_edge_us = now_us - static_cast<std::uint64_t>(std::llround(back_s * 1e6));
  }
  speed_mps_ = static_cast<float>(end_speed);
  now_us_ = now_us;
}

}  // namespace cyclops::fw::sim
