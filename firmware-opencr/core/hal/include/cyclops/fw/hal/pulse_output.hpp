#pragma once

#include <cstdint>

namespace cyclops::fw::hal {

// A 50 Hz servo-style PWM channel (ESC or steering servo) with 1 us resolution.
class PulseOutput {
 public:
  virtual void SetPulseUs(std::uint16_t pulse_us) = 0;

 protected:
  ~PulseOutput() = default;
};

}  // namespace cyclops::fw::hal
