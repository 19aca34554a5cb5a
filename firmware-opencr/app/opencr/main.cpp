// The OpenCR 1.0 firmware image: the core, on the board's peripherals (bsp/opencr). Two
// builds of this file: behind the ROBOTIS bootloader (CYCLOPS_BEHIND_BOOTLOADER=1, at
// 0x08040000, window watchdog) and bare (at 0x08000000, independent watchdog).

#include "../../bsp/cortex_m/cortex_m.hpp"
#include "../../bsp/opencr/board.hpp"
#include "../../bsp/opencr/flash_param_store.hpp"
#include "../../bsp/opencr/micros_clock.hpp"
#include "../../bsp/opencr/pwm.hpp"
#include "../../bsp/opencr/system.hpp"
#include "../../bsp/opencr/uart_link.hpp"
#include "../../bsp/opencr/watchdogs.hpp"
#include "../../bsp/opencr/wheel_encoder.hpp"
#include "cyclops/build_info.hpp"
#include "cyclops/fw/firmware.hpp"

namespace {

namespace fw = cyclops::fw;
namespace opencr = cyclops::fw::opencr;

#if CYCLOPS_BEHIND_BOOTLOADER
using Watchdog = opencr::WindowWatchdog;
Watchdog& MakeWatchdog() {
  static Watchdog watchdog;
  return watchdog;
}
#else
using Watchdog = opencr::IndependentWatchdog;
Watchdog& MakeWatchdog() {
  static Watchdog watchdog(100);
  return watchdog;
}
#endif

}  // namespace

extern "C" [[noreturn]] void FirmwareMain() {
  const cyclops_link_ResetCause reset_cause = opencr::ReadAndClearResetCause();
  opencr::ConfigureSystemClock();
  const fw::Params defaults = fw::Params::ForTruck(0);

  static opencr::MicrosClock clock;
  clock.Start();
  static opencr::TimerPulse esc(opencr::TimerPulse::Channel::kEscTim9Ch2,
                                static_cast<std::uint16_t>(defaults.esc_neutral_us));
  static opencr::TimerPulse servo(opencr::TimerPulse::Channel::kServoTim2Ch3,
                                  static_cast<std::uint16_t>(defaults.servo_center_us));
  opencr::ExtiWheelEncoder& encoder = opencr::Encoder(clock);
  encoder.Start();
  opencr::UartLink& link = opencr::Link();
  link.Start();
  static opencr::FlashParamStore store(Watchdog::Feed());
  opencr::EnableGpioPort(opencr::board::kStatusLedPort);
  opencr::ConfigureOutput(opencr::board::kStatusLedPort, opencr::board::kStatusLedPin);

  Watchdog& watchdog = MakeWatchdog();
  static fw::Firmware firmware(
      fw::hal::Board{clock, link, esc, servo, encoder, watchdog, store, reset_cause}, defaults,
      cyclops::kBuildId);

  // SysTick at 1 kHz only to wake the loop from WFI; interrupts on from here.
  namespace cm = cyclops::fw::cortex_m;
  cm::systick().rvr = opencr::board::kSysClockHz / 1000 - 1;
  cm::systick().cvr = 0;
  cm::systick().csr = 0x7;  // processor clock, interrupt, enable
  cm::EnableInterrupts();

  for (;;) {
    const std::uint64_t now = clock.NowUs();
    if (link.ReceivePending() || now >= firmware.next_deadline_us()) {
      firmware.Poll();
    }
    // The STATUS LED shows the loop alive: on for the first half of each second.
    opencr::WritePin(opencr::board::kStatusLedPort, opencr::board::kStatusLedPin,
                     now % 1'000'000 < 500'000);
    cm::WaitForInterrupt();
  }
}
