// The firmware core's cost per 10 ms of driving, on the emulated Cortex-M7: the workload of
// tests/bench/fw_tick_cost.cpp (a control tick, a DriveCommand every 20 ms, telemetry at its
// rate), timed with CMSDK TIMER0. Run under -icount shift=0, one instruction is one emulated
// nanosecond, so 25 MHz timer ticks count instructions in steps of 40. Prints BENCH lines.

#include "../../bsp/qemu/cmsdk.hpp"
#include "../../bsp/qemu/semihosting.hpp"
#include "../../bsp/qemu/timer_clock.hpp"
#include "cyclops/fw/firmware.hpp"
#include "cyclops/fw/ram_param_store.hpp"
#include "cyclops/link/endpoint.hpp"
#include "loopback_channel.hpp"

namespace {

namespace fw = cyclops::fw;
namespace link = cyclops::link;
namespace qemu = cyclops::fw::qemu;

struct SetClock final : fw::hal::Clock {
  std::uint64_t NowUs() const override { return now_us; }
  std::uint64_t now_us = 1'000'000;
};
struct NullPulse final : fw::hal::PulseOutput {
  void SetPulseUs(std::uint16_t) override {}
};
struct NoWatchdog final : fw::hal::Watchdog {
  void Kick() override {}
};
// 1 m/s on the default wheel: an edge every 4.45 ms.
struct TurningEncoder final : fw::hal::WheelEncoder {
  explicit TurningEncoder(const SetClock& c) : clock(c) {}
  fw::hal::EncoderReading Read() const override {
    return {static_cast<std::int32_t>(clock.now_us / 4450), clock.now_us / 4450 * 4450};
  }
  const SetClock& clock;
};

// Returns emulated instructions per 10 ms over `ticks` control ticks.
unsigned long long Measure(const fw::Params& params, int ticks) {
  static qemu::TimerClock timer;
  SetClock clock;
  qemu::LoopbackChannel channel;
  NullPulse esc;
  NullPulse servo;
  TurningEncoder encoder(clock);
  NoWatchdog watchdog;
  fw::RamParamStore store;
  fw::Firmware firmware(fw::hal::Board{clock, channel, esc, servo, encoder, watchdog, store,
                                       cyclops_link_ResetCause_RESET_CAUSE_POWER_ON},
                        params, "tick-cost");
  link::Endpoint host;
  const cyclops_link_Hello hello = link::HostHello(1);
  channel.to_firmware.Push(host.Encode(hello));
  firmware.Poll();

  std::uint64_t firmware_ticks = 0;
  std::uint32_t sequence = 0;
  const int warmup_ms = 200;
  for (int ms = 0; ms < warmup_ms + ticks * 10; ++ms) {
    clock.now_us += 1000;
    const bool command_due = clock.now_us % 20'000 == 0;
    if (command_due) {
      cyclops_link_DriveCommand c = cyclops_link_DriveCommand_init_zero;
      c.sequence = ++sequence;
      c.speed_ref_mps = 1.2f;
      c.steering_rad = -0.0873f;
      c.arm = sequence == 1;
      // A whole stop path, as the truck stack sends with every command.
      c.stop_path_step_m = 0.2f;
      c.stop_path_rad_count = 8;
      for (pb_size_t k = 0; k < c.stop_path_rad_count; ++k) {
        c.stop_path_rad[k] = -0.0873f + 0.01f * static_cast<float>(k);
      }
      channel.to_firmware.Push(host.Encode(c));
    }
    if (!command_due && clock.now_us < firmware.next_deadline_us()) {
      continue;
    }
    const std::uint64_t before = timer.Ticks();
    firmware.Poll();
    const std::uint64_t after = timer.Ticks();
    if (ms >= warmup_ms) {
      firmware_ticks += after - before;
    }
    std::uint8_t drain[256];
    while (channel.to_host.Pop(drain) > 0) {
    }
  }
  if (firmware.gate().mode() != cyclops_link_Mode_MODE_ARMED) {
    qemu::Write("tick_cost: the firmware did not arm\n");
    qemu::Exit(1);
  }
  return firmware_ticks * (1'000'000'000ull / qemu::kSysClockHz) / static_cast<unsigned>(ticks);
}

void Report(const char* name, unsigned long long value) {
  qemu::Write("BENCH ");
  qemu::Write(name);
  qemu::Write(" ");
  qemu::WriteUnsigned(value);
  qemu::Write(" instructions/tick\n");
}

}  // namespace

extern "C" [[noreturn]] void FirmwareMain() {
  fw::Params params = fw::Params::ForTruck(0);
  Report("fw_tick_with_telemetry_target", Measure(params, 1000));
  params.telemetry_period_ms = 1000.0f;
  Report("fw_tick_control_and_commands_target", Measure(params, 1000));
  qemu::Exit(0);
}
