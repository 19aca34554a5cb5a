#include "timer_clock.hpp"

#include "cmsdk.hpp"

namespace cyclops::fw::qemu {

TimerClock::TimerClock() {
  timer0().ctrl = 0;
  timer0().reload = 0xFFFFFFFFu;
  timer0().value = 0xFFFFFFFFu;
  timer0().ctrl = 0x1;
}

std::uint64_t TimerClock::Ticks() const {
  const std::uint32_t elapsed = 0xFFFFFFFFu - timer0().value;
  if (elapsed < last_elapsed_) {
    high_ += 1ull << 32;
  }
  last_elapsed_ = elapsed;
  return high_ | elapsed;
}

}  // namespace cyclops::fw::qemu
