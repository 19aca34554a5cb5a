// Firmware in the loop, entirely on the emulated Cortex-M7 (run under -icount, so emulated
// time is exact and every run identical): the firmware core, the bench plant, and a test host
// speaking the link protocol through a loopback channel. It checks that a commanded speed is
// reached and that the command watchdog trips in time when the host falls silent, prints the
// figures as BENCH lines, and exits 0 on success (semihosting), or the number of the failed
// check.

#include <cmath>

#include "../../bsp/qemu/semihosting.hpp"
#include "../../bsp/qemu/timer_clock.hpp"
#include "cyclops/fw/firmware.hpp"
#include "cyclops/fw/ram_param_store.hpp"
#include "cyclops/link/endpoint.hpp"
#include "loopback_channel.hpp"
#include "plant.hpp"

namespace {

namespace fw = cyclops::fw;
namespace link = cyclops::link;
namespace qemu = cyclops::fw::qemu;

struct NoWatchdog final : fw::hal::Watchdog {
  void Kick() override {}
};

struct Bench {
  const fw::Params params = fw::Params::ForTruck(1);
  qemu::TimerClock clock;
  qemu::LoopbackChannel channel;
  fw::sim::Plant plant{fw::sim::Plant::Defaults(params.motor_a_mps_per_us2,
                                                params.motor_b_mps_per_us, params.motor_c_mps)};
  NoWatchdog watchdog;
  fw::RamParamStore store;
  fw::Firmware firmware{fw::hal::Board{clock, channel, plant.esc(), plant.servo(), plant, watchdog,
                                       store, cyclops_link_ResetCause_RESET_CAUSE_POWER_ON},
                        params, "selftest"};
  link::Endpoint host;
  std::uint32_t command_sequence = 0;
  std::uint64_t last_command_us = 0;
  bool session = false;
  cyclops_link_Telemetry telemetry = cyclops_link_Telemetry_init_zero;

  template <class Message>
  void Send(const Message& message) {
    channel.to_firmware.Push(host.Encode(message));
  }

  void Command(float speed_mps, bool arm) {
    last_command_us = clock.NowUs();
    cyclops_link_DriveCommand c = cyclops_link_DriveCommand_init_zero;
    c.sequence = ++command_sequence;
    c.speed_ref_mps = speed_mps;
    c.arm = arm;
    Send(c);
  }

  // Runs the board's main loop until `us` of emulated time have passed.
  void Run(std::uint64_t us) {
    const std::uint64_t end = clock.NowUs() + us;
    while (clock.NowUs() < end) {
      plant.Advance(clock.NowUs());
      firmware.Poll();
      std::uint8_t bytes[64];
      for (std::size_t n; (n = channel.to_host.Pop(bytes)) > 0;) {
        host.Receive(std::span(bytes, n), [&](const link::AnyMessage& m) {
          if (m.type == link::MessageType::kHello) {
            session = m.hello.session_id == 0x5E1F7E57u;
          } else if (m.type == link::MessageType::kTelemetry) {
            telemetry = m.telemetry;
          }
        });
      }
    }
  }
};

void Report(const char* name, unsigned long long value, const char* unit) {
  qemu::Write("BENCH ");
  qemu::Write(name);
  qemu::Write(" ");
  qemu::WriteUnsigned(value);
  qemu::Write(" ");
  qemu::Write(unit);
  qemu::Write("\n");
}

[[noreturn]] void Fail(int check, const char* what) {
  qemu::Write("selftest FAILED: ");
  qemu::Write(what);
  qemu::Write("\n");
  qemu::Exit(check);
}

}  // namespace

extern "C" [[noreturn]] void FirmwareMain() {
  static Bench b;
  b.Run(20'000);
  const cyclops_link_Hello hello = link::HostHello(0x5E1F7E57u);
  b.Send(hello);
  b.Run(20'000);
  if (!b.session || !b.firmware.session_open()) {
    Fail(1, "no session after the host Hello");
  }

  // Drive at 1.0 m/s for 3 s, a command every 20 ms.
  const float target = 1.0f;
  std::uint64_t settled_at_us = 0;
  const std::uint64_t start_us = b.clock.NowUs();
  for (int i = 0; i < 150; ++i) {
    b.Command(target, i == 0);
    b.Run(20'000);
    const bool within = std::fabs(b.plant.speed_mps() - target) <= 0.02f * target;
    if (within && settled_at_us == 0) {
      settled_at_us = b.clock.NowUs() - start_us;
    } else if (!within) {
      settled_at_us = 0;
    }
  }
  if (b.firmware.gate().mode() != cyclops_link_Mode_MODE_ARMED) {
    Fail(2, "not armed while driving");
  }
  if (settled_at_us == 0 || std::fabs(b.firmware.speed_mps() - target) > 0.02f * target) {
    Fail(3, "the commanded speed was not reached within 2 %");
  }
  Report("fil_speed_settling_2pct_ms", settled_at_us / 1000, "ms");
  Report("fil_speed_mm_per_s", static_cast<unsigned long long>(b.firmware.speed_mps() * 1000.0f),
         "mm/s");

  // The host falls silent: the command watchdog must trip within its 100 ms and one tick.
  const std::uint64_t last_command_us = b.last_command_us;
  std::uint64_t tripped_us = 0;
  while (b.clock.NowUs() - last_command_us < 1'000'000) {
    b.Run(100);
    if (tripped_us == 0 && b.firmware.gate().mode() == cyclops_link_Mode_MODE_FAILSAFE) {
      tripped_us = b.clock.NowUs() - last_command_us;
      if (b.plant.esc_pulse_us() != 1500) {
        Fail(7, "the throttle was not cut when the watchdog tripped");
      }
    }
    if (b.firmware.gate().mode() == cyclops_link_Mode_MODE_DISARMED) {
      break;
    }
  }
  const std::uint64_t disarmed_us = b.clock.NowUs() - last_command_us;
  Report("fil_watchdog_trip_us", tripped_us, "us");
  Report("fil_disarm_us", disarmed_us, "us");
  if (tripped_us < 100'000 || tripped_us > 110'000 + 200) {
    Fail(4, "the command watchdog did not trip within 100 ms + one 10 ms tick");
  }
  if (disarmed_us < 500'000 || disarmed_us > 510'000 + 200 || b.plant.esc_pulse_us() != 1500) {
    Fail(5, "not disarmed and neutral 500 ms after the last command");
  }
  // The telemetry the host received (one period later) says the same.
  b.Run(30'000);
  if (b.telemetry.mode != cyclops_link_Mode_MODE_DISARMED ||
      (b.telemetry.faults & cyclops_link_Fault_FAULT_WATCHDOG_TRIPPED) == 0) {
    Fail(6, "telemetry does not report the watchdog trip");
  }
  qemu::Write("selftest passed\n");
  qemu::Exit(0);
}
