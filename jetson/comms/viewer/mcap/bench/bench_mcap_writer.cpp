// What McapWriter::Write costs the simulator's thread: a ~300-byte JSON message (a truck's
// state) and a ~20 KB blob (a compressed camera frame), with the default options (zstd level 1,
// 1 MiB chunks compressed in the background) and uncompressed.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "cyclops/comms/viewer/mcap_writer.hpp"

namespace {

using cyclops::comms::viewer::ChannelSpec;
using cyclops::comms::viewer::McapOptions;
using cyclops::comms::viewer::McapWriter;

std::string JsonMessage() {
  std::string json =
      R"({"timestamp":{"sec":12,"nsec":345678901},"truck":"fv1","mode":"normal",)"
      R"("speed_mps":0.8123,"target_speed_mps":0.8,"gap_m":0.7964,"target_gap_m":0.8,)"
      R"("lateral_offset_m":0.0123,"heading_rad":-0.0042,"steering_rad":0.0311,)"
      R"("lane_confidence":0.97,"lidar_confidence":0.99,"faults":[],"v2v_age_s":0.021,)"
      R"("camera_age_s":0.033,"lidar_age_s":0.071,"pad":")";
  json.resize(296, 'x');
  return json + "\"}";
}

std::string Blob() {
  std::string blob(20 * 1024, '\0');
  std::uint32_t state = 12345;
  for (char& c : blob) {  // incompressible, as a JPEG is
    state = state * 1664525u + 1013904223u;
    c = static_cast<char>(state >> 24);
  }
  return blob;
}

// To /dev/null, the disk drops out: what is left is encoding, compression and the pipeline.
void WriteMessages(benchmark::State& state, const std::string& payload, int zstd_level,
                   bool to_dev_null) {
  const std::filesystem::path path =
      to_dev_null ? std::filesystem::path("/dev/null")
                  : std::filesystem::temp_directory_path() /
                        ("bench_mcap_writer_" + std::to_string(getpid()) + ".mcap");
  McapOptions options;
  options.zstd_level = zstd_level;
  auto opened = McapWriter::Open(path.string(), options);
  if (!opened.ok()) {
    state.SkipWithError(opened.status().message().c_str());
    return;
  }
  McapWriter& writer = **opened;
  ChannelSpec spec;
  spec.topic = "/bench";
  spec.schema_name = "cyclops.Bench";
  spec.schema = "{}";
  const auto channel = writer.AddChannel(spec);
  const std::span data(reinterpret_cast<const std::uint8_t*>(payload.data()), payload.size());
  std::int64_t time_ns = 0;
  for (auto _ : state) {
    writer.Write(channel, time_ns, time_ns, data);
    time_ns += 1'000'000;
  }
  // Outside the timing: the last chunks' compression, and the summary.
  const auto closed = writer.Close();
  if (!closed.ok()) {
    state.SkipWithError(closed.message().c_str());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(payload.size()));
  if (!to_dev_null) {
    std::filesystem::remove(path);
  }
}

void BM_McapWriteJson300B(benchmark::State& state) {
  WriteMessages(state, JsonMessage(), static_cast<int>(state.range(0)), state.range(1) != 0);
}
void BM_McapWriteBlob20KB(benchmark::State& state) {
  WriteMessages(state, Blob(), static_cast<int>(state.range(0)), state.range(1) != 0);
}

// Real time: the caller waits for the worker once four chunks are pending, so that is the
// sustained rate; CPU time is the caller's own share. Args: zstd level (0 = uncompressed),
// 1 = to /dev/null.
BENCHMARK(BM_McapWriteJson300B)
    ->ArgNames({"zstd", "devnull"})
    ->ArgsProduct({{1, 0}, {0, 1}})
    ->UseRealTime();
BENCHMARK(BM_McapWriteBlob20KB)
    ->ArgNames({"zstd", "devnull"})
    ->ArgsProduct({{1, 0}, {0, 1}})
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
