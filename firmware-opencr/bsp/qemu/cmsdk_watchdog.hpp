#pragma once

#include "cyclops/fw/hal/watchdog.hpp"

namespace cyclops::fw::qemu {

// The CMSDK APB watchdog: interrupt at the first expiry, reset at the second. Loaded for
// `timeout_ms` per expiry; QEMU resets (or, with -no-reboot, exits) when it bites.
class CmsdkWatchdogTimer final : public hal::Watchdog {
 public:
  explicit CmsdkWatchdogTimer(unsigned timeout_ms);
  void Kick() override;
};

}  // namespace cyclops::fw::qemu
