#pragma once

#include <cstdint>

#include "cyclops/fw/hal/watchdog.hpp"

namespace cyclops::fw::opencr {

// The register write that feeds a watchdog, for code that must not call into flash (the flash
// driver's wait loop runs from RAM while the flash is busy).
struct WatchdogFeed {
  volatile std::uint32_t* reg;
  std::uint32_t value;
};

// Which hardware watchdog an image uses. An IWDG reset makes the ROBOTIS bootloader stay in
// itself (it jumps to the application only when the IWDG reset flag is clear), which would
// leave a truck dead until a power cycle; so the image behind that bootloader uses the window
// watchdog, and the bare image (no ROBOTIS bootloader) the independent one.

// IWDG on the ~32 kHz LSI: /32 prescaler, about 1 kHz; resets after `timeout_ms`. Once
// started it cannot be stopped. Chosen for the bare image.
class IndependentWatchdog final : public hal::Watchdog {
 public:
  explicit IndependentWatchdog(unsigned timeout_ms);
  void Kick() override;
  static WatchdogFeed Feed();
};

// WWDG on PCLK1 (54 MHz) / 4096 / 8 = 1.65 kHz: 64 counts, resets 38.8 ms after the last kick;
// the window is open all the way, so an early kick is not a reset. Chosen behind the bootloader.
class WindowWatchdog final : public hal::Watchdog {
 public:
  WindowWatchdog();
  void Kick() override;
  static WatchdogFeed Feed();
};

}  // namespace cyclops::fw::opencr
