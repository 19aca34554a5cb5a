#pragma once

#include <cstdint>

namespace cyclops::fw {

// The inverse of the truck's motor map f(p) = a p^2 + b p + c (paper eq. (4)-(5)): the ESC pulse
// that makes the truck settle at a speed. Only the rising branch below the vertex is used; beyond
// the vertex (the truck's top speed) the pulse clamps there.
class MotorMap {
 public:
  // a <= 0 < b, vertex above neutral (ParamsConsistent holds).
  MotorMap(float a_mps_per_us2, float b_mps_per_us, float c_mps, float neutral_us, float max_us);

  // ESC pulse for a saturated speed command: neutral for command <= 0, else f^-1 clamped to
  // [neutral, max].
  std::uint16_t PulseUs(float command_mps) const;

  // f(p), for tests and telemetry tools.
  float SpeedMps(float pulse_us) const;

  float top_speed_mps() const { return top_speed_mps_; }

 private:
  float a_;
  float b_;
  float c_;
  float neutral_us_;
  float max_us_;
  // f(p) = top_speed - k (p - vertex)^2 with k = -a: no cancellation in single precision.
  float vertex_us_;
  float top_speed_mps_;
};

}  // namespace cyclops::fw
