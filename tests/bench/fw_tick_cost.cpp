// Instructions the firmware core spends per 10 ms of driving: one control tick (speed estimate,
// speed loop, motor and steering maps, watchdog) with the link traffic of that time at the
// default rates (half a DriveCommand received, half a Telemetry and a twentieth of a Heartbeat
// sent), counted by callgrind over 10 s of firmware time after a warm-up. Run by cost.sh.
// With an argument "commands", telemetry drops to 1 Hz: the control tick and command handling
// alone.

#include <valgrind/callgrind.h>

#include <cstdio>
#include <string_view>

#include "firmware_bench.hpp"

int main(int argc, char** argv) {
  constexpr int kWarmupMs = 200;
  constexpr int kMeasuredMs = 10'000;
  cyclops::fw::Params params = cyclops::fw::Params::ForTruck(0);
  if (argc > 1 && std::string_view(argv[1]) == "commands") {
    params.telemetry_period_ms = 1000.0f;
  }
  cyclops::bench::FirmwareOnSpans bench(params);
  for (int i = 0; i < kWarmupMs; ++i) {
    bench.RunOneMillisecond();
  }
  CALLGRIND_TOGGLE_COLLECT;
  for (int i = 0; i < kMeasuredMs; ++i) {
    bench.RunOneMillisecond();
  }
  CALLGRIND_TOGGLE_COLLECT;
  const bool armed = bench.firmware().gate().mode() == cyclops_link_Mode_MODE_ARMED;
  std::printf("ticks %d armed %d\n", kMeasuredMs / 10, armed ? 1 : 0);
  return armed ? 0 : 1;
}
