#pragma once

namespace cyclops::fw::hal {

// The hardware watchdog. The core kicks it once per control tick, so a stuck loop resets the MCU.
class Watchdog {
 public:
  virtual void Kick() = 0;

 protected:
  ~Watchdog() = default;
};

}  // namespace cyclops::fw::hal
