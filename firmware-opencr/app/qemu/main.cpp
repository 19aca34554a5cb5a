// The firmware image for QEMU's mps2-an500 (Cortex-M7, the OpenCR's core and FPU flags): the
// same core as the OpenCR, serving the link on UART0 (-serial pty for libserialport, or a
// socket), with the bench plant closing the speed loop on the emulated CPU.

#include "../../bsp/cortex_m/cortex_m.hpp"
#include "../../bsp/qemu/cmsdk_watchdog.hpp"
#include "../../bsp/qemu/timer_clock.hpp"
#include "../../bsp/qemu/uart_channel.hpp"
#include "cyclops/build_info.hpp"
#include "cyclops/fw/firmware.hpp"
#include "cyclops/fw/ram_param_store.hpp"
#include "plant.hpp"

extern "C" [[noreturn]] void FirmwareMain() {
  namespace fw = cyclops::fw;
  const fw::Params params = fw::Params::ForTruck(0);
  static fw::qemu::TimerClock clock;
  static fw::qemu::UartChannel uart;
  static fw::sim::Plant plant(fw::sim::Plant::Defaults(
      params.motor_a_mps_per_us2, params.motor_b_mps_per_us, params.motor_c_mps));
  static fw::qemu::CmsdkWatchdogTimer watchdog(250);
  static fw::RamParamStore store;
  static fw::Firmware firmware(
      fw::hal::Board{clock, uart, plant.esc(), plant.servo(), plant, watchdog, store,
                     cyclops_link_ResetCause_RESET_CAUSE_POWER_ON},
      params, cyclops::kBuildId);
  for (;;) {
    plant.Advance(clock.NowUs());
    if (uart.ReceivePending() || clock.NowUs() >= firmware.next_deadline_us()) {
      firmware.Poll();
    }
    uart.Flush();
  }
}
