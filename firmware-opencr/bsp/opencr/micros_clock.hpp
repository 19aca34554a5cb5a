#pragma once

#include <cstdint>

#include "cyclops/fw/hal/clock.hpp"

namespace cyclops::fw::opencr {

// Microseconds since boot from TIM5 (32 bits at 1 MHz), extended to 64 bits by the main loop,
// which reads it far more often than the 71 minutes a wrap takes.
class MicrosClock final : public hal::Clock {
 public:
  void Start();
  std::uint64_t NowUs() const override;
  // The raw counter, for interrupt handlers (which must not touch the extension state).
  static std::uint32_t Now32();

 private:
  mutable std::uint32_t last_ = 0;
  mutable std::uint64_t high_ = 0;
};

}  // namespace cyclops::fw::opencr
