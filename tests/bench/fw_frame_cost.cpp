// Instructions the firmware core spends on one DriveCommand frame (read, deframe, decode, gate),
// counted by callgrind over kMeasured frames after a warm-up. Run by fw_frame_cost.sh:
//   valgrind --tool=callgrind --collect-atstart=no build/release/tests/bench_fw_frame_cost

#include <valgrind/callgrind.h>

#include <cstdio>

#include "firmware_bench.hpp"

int main() {
  constexpr int kWarmup = 64;
  constexpr int kMeasured = 1000;
  cyclops::bench::FirmwareOnSpans bench;
  for (int i = 0; i < kWarmup; ++i) {
    bench.FeedNextCommand();
  }
  CALLGRIND_TOGGLE_COLLECT;
  for (int i = 0; i < kMeasured; ++i) {
    bench.FeedNextCommand();
  }
  CALLGRIND_TOGGLE_COLLECT;
  const bool armed = bench.firmware().gate().mode() == cyclops_link_Mode_MODE_ARMED;
  const bool accepted = bench.firmware().link_counters().commands_rejected == 0;
  std::printf("frames %d armed %d accepted %d\n", kMeasured, armed ? 1 : 0, accepted ? 1 : 0);
  return armed && accepted ? 0 : 1;
}
