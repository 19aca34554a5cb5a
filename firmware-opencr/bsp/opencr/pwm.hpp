#pragma once

#include <cstdint>

#include "cyclops/fw/hal/pulse_output.hpp"

namespace cyclops::fw::opencr {

// A 50 Hz, 1 us resolution servo pulse on one timer channel (the stock core had 4.88 us).
class TimerPulse final : public hal::PulseOutput {
 public:
  enum class Channel { kServoTim2Ch3, kEscTim9Ch2 };
  TimerPulse(Channel channel, std::uint16_t initial_us);
  void SetPulseUs(std::uint16_t pulse_us) override;

 private:
  Channel channel_;
};

}  // namespace cyclops::fw::opencr
