#include "cmsdk_watchdog.hpp"

#include "cmsdk.hpp"

namespace cyclops::fw::qemu {
namespace {
constexpr std::uint32_t kUnlock = 0x1ACCE551u;
}

CmsdkWatchdogTimer::CmsdkWatchdogTimer(unsigned timeout_ms) {
  watchdog().lock = kUnlock;
  watchdog().load = kSysClockHz / 1000 * timeout_ms;
  watchdog().control = 0x3;  // count, and reset on the second expiry
  watchdog().lock = 0;
}

void CmsdkWatchdogTimer::Kick() {
  watchdog().lock = kUnlock;
  watchdog().intclr = 1;  // reloads the counter
  watchdog().lock = 0;
}

}  // namespace cyclops::fw::qemu
