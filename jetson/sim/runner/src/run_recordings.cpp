#include "run_recordings.hpp"

#include <filesystem>
#include <system_error>

#include "cyclops/sim/runner.hpp"
#include "cyclops/truck/recording.hpp"

namespace cyclops::sim {

Result<RecordSinks> OpenRecordings(const Scenario& scenario, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    return Status(StatusCode::kUnavailable, dir + ": " + ec.message());
  }
  Result<std::uint32_t> crc = truck::FileCrc32(scenario.file);
  if (!crc.ok()) {
    return crc.status();
  }
  RecordSinks sinks;
  sinks.reserve(scenario.trucks.size());
  for (std::size_t i = 0; i < scenario.trucks.size(); ++i) {
    const truck::RecordingMetadata meta = {
        {"origin", "cyclops-sim"},
        {"scenario", std::filesystem::absolute(scenario.file).string()},
        {"scenario_crc32", std::to_string(*crc)},
        {"truck", scenario.trucks[i].name},
        {"truck_index", std::to_string(i)},
        {"seed", std::to_string(scenario.seed)}};
    Result<truck::RecordingWriter> w =
        truck::RecordingWriter::Create(RecordingPath(dir, scenario.trucks[i].name), meta);
    if (!w.ok()) {
      return w.status();
    }
    // The run waits for the disk rather than lose the recording: it is not real time.
    sinks.push_back(std::make_unique<truck::FileRecordSink>(
        std::move(w).value(), truck::FileRecordSink::kDefaultMaxQueuedBytes,
        truck::FileRecordSink::WhenBehind::kWait));
  }
  return sinks;
}

}  // namespace cyclops::sim
