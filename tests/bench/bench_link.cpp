// Link codec throughput: encode + frame and deframe + decode of the two messages that flow at
// 50 Hz (DriveCommand, Telemetry), and the firmware core's handling of one DriveCommand frame.
//   build/release/tests/bench_link

#include <benchmark/benchmark.h>

#include <vector>

#include "cyclops/fw/firmware.hpp"
#include "cyclops/link/endpoint.hpp"
#include "firmware_bench.hpp"

namespace {

namespace link = cyclops::link;

cyclops_link_DriveCommand SampleCommand() {
  cyclops_link_DriveCommand c = cyclops_link_DriveCommand_init_zero;
  c.sequence = 123456;
  c.speed_ref_mps = 1.2f;
  c.steering_rad = -0.0873f;
  return c;
}

cyclops_link_Telemetry SampleTelemetry() {
  cyclops_link_Telemetry t = cyclops_link_Telemetry_init_zero;
  t.sequence = 98765;
  t.mcu_time_us = 1'234'567'890;
  t.mode = cyclops_link_Mode_MODE_ARMED;
  t.speed_mps = 1.19f;
  t.encoder_count = 123456;
  t.speed_ref_mps = 1.2f;
  t.ff_term_mps = 1.2f;
  t.p_term_mps = 0.008f;
  t.i_term_mps = 0.21f;
  t.aw_term_mps = -0.0001f;
  t.command_mps = 1.418f;
  t.esc_pulse_us = 1731;
  t.servo_pulse_us = 1420;
  t.steering_rad = -0.0873f;
  t.last_command_sequence = 123456;
  t.last_command_age_us = 4321;
  return t;
}

template <class Message>
void BM_EncodeAndFrame(benchmark::State& state, const Message& message) {
  link::Endpoint endpoint;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto frame = endpoint.Encode(message);
    benchmark::DoNotOptimize(frame.data());
    bytes += frame.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  state.counters["frame_bytes"] =
      static_cast<double>(bytes) / static_cast<double>(state.iterations());
}

template <class Message>
void BM_DeframeAndDecode(benchmark::State& state, const Message& message) {
  link::Endpoint tx;
  const auto span = tx.Encode(message);
  const std::vector<std::uint8_t> frame(span.begin(), span.end());
  link::Endpoint rx;
  std::size_t decoded = 0;
  for (auto _ : state) {
    rx.Receive(frame, [&](const link::AnyMessage&) { ++decoded; });
  }
  if (decoded != static_cast<std::size_t>(state.iterations())) {
    state.SkipWithError("a frame failed to decode");
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(frame.size()) * state.iterations());
}

void BM_EncodeAndFrameDriveCommand(benchmark::State& s) {
  BM_EncodeAndFrame(s, SampleCommand());
}
void BM_EncodeAndFrameTelemetry(benchmark::State& s) {
  BM_EncodeAndFrame(s, SampleTelemetry());
}
void BM_DeframeAndDecodeDriveCommand(benchmark::State& s) {
  BM_DeframeAndDecode(s, SampleCommand());
}
void BM_DeframeAndDecodeTelemetry(benchmark::State& s) {
  BM_DeframeAndDecode(s, SampleTelemetry());
}

// The firmware core receiving one in-order DriveCommand while armed: read, deframe, decode,
// gate. No control tick falls due (the fake clock stands still).
void BM_FirmwareHandlesDriveCommand(benchmark::State& state) {
  cyclops::bench::FirmwareOnSpans bench;
  for (auto _ : state) {
    bench.FeedNextCommand();
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_EncodeAndFrameDriveCommand);
BENCHMARK(BM_EncodeAndFrameTelemetry);
BENCHMARK(BM_DeframeAndDecodeDriveCommand);
BENCHMARK(BM_DeframeAndDecodeTelemetry);
BENCHMARK(BM_FirmwareHandlesDriveCommand);

}  // namespace

BENCHMARK_MAIN();
