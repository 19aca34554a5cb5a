#include "cyclops/fw/motor_map.hpp"

#include <algorithm>
#include <cmath>

namespace cyclops::fw {

MotorMap::MotorMap(float a_mps_per_us2, float b_mps_per_us, float c_mps, float neutral_us,
                   float max_us)
    : a_(a_mps_per_us2), b_(b_mps_per_us), c_(c_mps), neutral_us_(neutral_us), max_us_(max_us) {
  if (a_ < 0.0f) {
    // Worked in double once, at construction; b^2/4a cancels badly in single precision.
    const double a = static_cast<double>(a_);
    const double b = static_cast<double>(b_);
    vertex_us_ = static_cast<float>(-b / (2.0 * a));
    top_speed_mps_ = static_cast<float>(static_cast<double>(c_) - b * b / (4.0 * a));
  } else {
    vertex_us_ = max_us_;
    top_speed_mps_ = SpeedMps(max_us_);
  }
}

float MotorMap::SpeedMps(float pulse_us) const {
  if (a_ < 0.0f) {
    const float d = pulse_us - vertex_us_;
    return top_speed_mps_ + a_ * d * d;
  }
  return b_ * pulse_us + c_;
}

std::uint16_t MotorMap::PulseUs(float command_mps) const {
  if (!(command_mps > 0.0f)) {
    return static_cast<std::uint16_t>(neutral_us_);
  }
  float pulse_us = 0.0f;
  if (command_mps >= top_speed_mps_) {
    pulse_us = vertex_us_;
  } else if (a_ < 0.0f) {
    pulse_us = vertex_us_ - std::sqrt((top_speed_mps_ - command_mps) / -a_);
  } else {
    pulse_us = (command_mps - c_) / b_;
  }
  pulse_us = std::clamp(pulse_us, neutral_us_, max_us_);
  return static_cast<std::uint16_t>(std::lround(pulse_us));
}

}  // namespace cyclops::fw
