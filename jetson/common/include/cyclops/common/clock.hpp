#pragma once

#include <chrono>

namespace cyclops {

using Duration = std::chrono::nanoseconds;
using TimePoint = std::chrono::time_point<std::chrono::steady_clock, Duration>;

// The control laws, filters and logs work in seconds as doubles; these are the one conversion.
constexpr double ToSeconds(Duration d) {
  return std::chrono::duration<double>(d).count();
}
// A stamp as seconds since its clock's epoch (the steady clock's boot, or a stepped clock's zero).
constexpr double ToSeconds(TimePoint t) {
  return ToSeconds(t.time_since_epoch());
}

// Monotonic time. The truck program uses the steady clock; the simulator and tests step their
// own, so that runs are deterministic.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual TimePoint Now() const = 0;
};

class SteadyClock final : public Clock {
 public:
  TimePoint Now() const override {
    return std::chrono::time_point_cast<Duration>(std::chrono::steady_clock::now());
  }
};

// A clock that reads its source only when latched: a program that latches it once per loop
// acts on one instant per cycle, whichever of its parts asks the time, and a recording of
// the cycle (truck/recording.hpp) replays exactly.
class LatchedClock final : public Clock {
 public:
  explicit LatchedClock(const Clock& source) : source_(source), now_(source.Now()) {}
  TimePoint Now() const override { return now_; }
  void Latch() { now_ = source_.Now(); }

 private:
  const Clock& source_;
  TimePoint now_;
};

// A clock that moves only when told to.
class ManualClock final : public Clock {
 public:
  TimePoint Now() const override { return now_; }
  void Advance(Duration d) { now_ += d; }
  void Set(TimePoint t) { now_ = t; }

 private:
  TimePoint now_{std::chrono::seconds(1)};
};

}  // namespace cyclops
