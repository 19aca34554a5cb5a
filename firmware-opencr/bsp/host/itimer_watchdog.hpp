#pragma once

#include <sys/time.h>

#include "cyclops/fw/hal/watchdog.hpp"

namespace cyclops::fw::host {

// A real watchdog for the host build: every kick re-arms a one-shot interval timer, and if the
// loop stops kicking, SIGALRM ends the process, as the IWDG would reset the MCU.
class ItimerWatchdog final : public hal::Watchdog {
 public:
  explicit ItimerWatchdog(long timeout_ms) : timeout_ms_(timeout_ms) {}
  void Kick() override {
    itimerval timer{};
    timer.it_value.tv_sec = timeout_ms_ / 1000;
    timer.it_value.tv_usec = (timeout_ms_ % 1000) * 1000;
    setitimer(ITIMER_REAL, &timer, nullptr);
  }

 private:
  long timeout_ms_;
};

}  // namespace cyclops::fw::host
