#pragma once

// Holds a simulation to the wall clock: the first call sets the origin, each later one returns
// once the wall clock has caught up with the simulated time given. A run slower than real time
// is not held back; it runs on as fast as it can.

#include <chrono>
#include <optional>
#include <thread>

namespace cyclops::apps {

class WallPacer {
 public:
  void Pace(double sim_s) {
    using Clock = std::chrono::steady_clock;
    const auto offset =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(sim_s));
    const auto now = Clock::now();
    if (!origin_) {
      origin_ = now - offset;
    }
    const auto due = *origin_ + offset;
    // Ahead by more than a millisecond: wait. Behind: run on.
    if (due - now > std::chrono::milliseconds(1)) {
      std::this_thread::sleep_until(due);
    }
  }

 private:
  std::optional<std::chrono::steady_clock::time_point> origin_;
};

}  // namespace cyclops::apps
