#pragma once

#include <cstdint>

namespace cyclops::fw {

// Steering angle to servo pulse: centre + scale * angle, clamped to asymmetric pulse limits,
// with the angle slew-rate limited so the servo is never asked for a step.
class SteeringMap {
 public:
  SteeringMap(float center_us, float scale_us_per_rad, float min_us, float max_us,
              float slew_rad_per_s);

  // New calibration or slew limit; the applied angle carries over.
  void Configure(float center_us, float scale_us_per_rad, float min_us, float max_us,
                 float slew_rad_per_s);

  // Moves the applied angle towards `target_rad` by at most slew * dt_s, within the angle range
  // the pulse limits allow. Returns the servo pulse.
  std::uint16_t Step(float target_rad, float dt_s);

  float angle_rad() const { return angle_rad_; }
  std::uint16_t pulse_us() const { return pulse_us_; }
  // The angle range the pulse limits allow (min <= 0 <= max).
  float min_angle_rad() const { return min_angle_rad_; }
  float max_angle_rad() const { return max_angle_rad_; }

 private:
  float center_us_ = 0.0f;
  float scale_us_per_rad_ = 1.0f;
  float min_us_ = 0.0f;
  float max_us_ = 0.0f;
  float slew_rad_per_s_ = 0.0f;
  float min_angle_rad_ = 0.0f;
  float max_angle_rad_ = 0.0f;
  float angle_rad_ = 0.0f;
  std::uint16_t pulse_us_;
};

}  // namespace cyclops::fw
