#pragma once

#include <time.h>

#include <cstdint>

#include "cyclops/fw/hal/clock.hpp"

namespace cyclops::fw::host {

// CLOCK_MONOTONIC, counted from construction like an MCU's timer from reset.
class HostClock final : public hal::Clock {
 public:
  HostClock() : start_us_(Monotonic()) {}
  std::uint64_t NowUs() const override { return Monotonic() - start_us_; }

 private:
  static std::uint64_t Monotonic() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000u +
           static_cast<std::uint64_t>(ts.tv_nsec) / 1000u;
  }
  std::uint64_t start_us_;
};

}  // namespace cyclops::fw::host
