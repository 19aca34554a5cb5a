#include "cyclops/fw/encoder_speed.hpp"

#include <cmath>
#include <numbers>

namespace cyclops::fw {

EncoderSpeed::EncoderSpeed(float counts_per_rev, float wheel_diameter_m, float filter_hz,
                           float zero_speed_timeout_s) {
  Configure(counts_per_rev, wheel_diameter_m, filter_hz, zero_speed_timeout_s);
}

void EncoderSpeed::Configure(float counts_per_rev, float wheel_diameter_m, float filter_hz,
                             float zero_speed_timeout_s) {
  metres_per_count_ = std::numbers::pi_v<float> * wheel_diameter_m / counts_per_rev;
  filter_hz_ = filter_hz;
  zero_speed_timeout_us_ = static_cast<std::uint64_t>(zero_speed_timeout_s * 1e6f);
}

float EncoderSpeed::Update(const hal::EncoderReading& reading, std::uint64_t now_us, float dt_s) {
  const std::int32_t counts = reading.count - last_count_;
  if (counts != 0 && have_edge_ && reading.last_edge_us > last_edge_us_) {
    const float span_s = static_cast<float>(reading.last_edge_us - last_edge_us_) * 1e-6f;
    raw_mps_ = static_cast<float>(counts) * metres_per_count_ / span_s;
  } else if (counts == 0 && have_edge_) {
    const std::uint64_t since_edge_us = now_us > last_edge_us_ ? now_us - last_edge_us_ : 0;
    if (since_edge_us >= zero_speed_timeout_us_) {
      raw_mps_ = 0.0f;
    } else if (since_edge_us > 0) {
      const float bound = metres_per_count_ / (static_cast<float>(since_edge_us) * 1e-6f);
      raw_mps_ = std::copysign(std::fmin(std::fabs(raw_mps_), bound), raw_mps_);
    }
  }
  if (counts != 0) {
    have_edge_ = true;
    last_edge_us_ = reading.last_edge_us;
    last_count_ = reading.count;
  }
  // Discretised first-order low-pass; exact for a constant input over dt.
  const float alpha = 1.0f - std::exp(-2.0f * std::numbers::pi_v<float> * filter_hz_ * dt_s);
  filtered_mps_ += alpha * (raw_mps_ - filtered_mps_);
  return filtered_mps_;
}

}  // namespace cyclops::fw
