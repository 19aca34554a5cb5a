#pragma once

#include <cstdint>

#include "cyclops/fw/hal/clock.hpp"

namespace cyclops::fw::qemu {

// Microseconds from CMSDK TIMER0, free-running down from 2^32 - 1 at 25 MHz, extended to 64
// bits in software. It wraps every 172 s, so NowUs must run at least that often (the main loop
// calls it thousands of times a second).
class TimerClock final : public hal::Clock {
 public:
  TimerClock();
  std::uint64_t NowUs() const override { return Ticks() / 25; }
  // Raw 25 MHz ticks (40 ns of emulated time; one instruction is 1 ns under -icount shift=0).
  std::uint64_t Ticks() const;

 private:
  mutable std::uint32_t last_elapsed_ = 0;
  mutable std::uint64_t high_ = 0;
};

}  // namespace cyclops::fw::qemu
