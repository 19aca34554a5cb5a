#pragma once

#include <cstdint>

namespace cyclops::fw::hal {

// Monotonic time since boot. On the OpenCR a free-running timer extended to 64 bits; in the host
// build CLOCK_MONOTONIC or the simulator's clock.
class Clock {
 public:
  virtual std::uint64_t NowUs() const = 0;

 protected:
  ~Clock() = default;
};

}  // namespace cyclops::fw::hal
