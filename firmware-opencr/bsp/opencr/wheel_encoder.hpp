#pragma once

#include <cstdint>

#include "cyclops/fw/hal/wheel_encoder.hpp"
#include "micros_clock.hpp"

namespace cyclops::fw::opencr {

// The wheel encoder: every edge of channel A (PB4, EXTI4) interrupts; channel B (PG6) read at
// that moment gives the direction (x2 decoding: 60 counts per wheel revolution on the trucks).
// Forward is A leading B; swap the two wires if the speed reads negative going forward.
class ExtiWheelEncoder final : public hal::WheelEncoder {
 public:
  explicit ExtiWheelEncoder(const MicrosClock& clock) : clock_(clock) {}
  void Start();
  hal::EncoderReading Read() const override;

  // From EXTI4_IRQHandler.
  void OnEdge();

 private:
  const MicrosClock& clock_;
  volatile std::int32_t count_ = 0;
  volatile std::uint32_t last_edge_us32_ = 0;
  volatile bool any_edge_ = false;
};

ExtiWheelEncoder& Encoder(const MicrosClock& clock);

}  // namespace cyclops::fw::opencr
