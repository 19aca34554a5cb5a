#pragma once

#include <cstdint>

#include "cyclops/common/clock.hpp"
#include "cyclops/fw/hal/clock.hpp"

namespace cyclops::sim {

// The simulation's time, as the firmware core (microseconds since boot) and the Jetson side
// (a steady TimePoint) read it. Only the world advances it.
class SimClock final : public Clock, public fw::hal::Clock {
 public:
  TimePoint Now() const override { return TimePoint(std::chrono::microseconds(now_us_)); }
  std::uint64_t NowUs() const override { return now_us_; }
  double seconds() const { return static_cast<double>(now_us_) * 1e-6; }
  void Advance(std::uint64_t us) { now_us_ += us; }

 private:
  // Not zero: some code takes 0 as "never".
  std::uint64_t now_us_ = 1'000'000;
};

}  // namespace cyclops::sim
