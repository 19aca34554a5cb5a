#include "cyclops/sim/replay_recording.hpp"

#include <cstdlib>

#include "cyclops/sim/runner.hpp"
#include "cyclops/sim/scenario.hpp"
#include "cyclops/truck/recording.hpp"

namespace cyclops::sim {

Result<SimReplay> ReplayRecording(const std::string& path) {
  Result<truck::RecordingReader> reader = truck::RecordingReader::Open(path);
  if (!reader.ok()) {
    return reader.status();
  }
  if (reader->Meta("origin") != "cyclops-sim") {
    return Status(StatusCode::kInvalidArgument,
                  path + ": not a simulator recording (origin '" + reader->Meta("origin") + "')");
  }
  SimReplay out;
  out.scenario = reader->Meta("scenario");
  out.truck = reader->Meta("truck");
  Result<Scenario> scenario = Scenario::Load(out.scenario);
  if (!scenario.ok()) {
    return Status(scenario.status().code(),
                  path + ": the scenario it was recorded from: " + scenario.status().message());
  }
  Result<std::uint32_t> crc = truck::FileCrc32(out.scenario);
  if (!crc.ok()) {
    return crc.status();
  }
  if (std::to_string(*crc) != reader->Meta("scenario_crc32")) {
    return Status(StatusCode::kFailedPrecondition,
                  path + ": " + out.scenario +
                      " has changed since the recording: a replay would run another program");
  }
  std::size_t index = scenario->trucks.size();
  for (std::size_t i = 0; i < scenario->trucks.size(); ++i) {
    if (scenario->trucks[i].name == out.truck) {
      index = i;
    }
  }
  if (index == scenario->trucks.size() || std::to_string(index) != reader->Meta("truck_index")) {
    return Status(StatusCode::kInvalidArgument,
                  path + ": the scenario has no truck '" + out.truck + "' at its recorded place");
  }
  const Result<TruckProgramSpec> spec_or = ProgramSpecFor(*scenario, index);
  if (!spec_or.ok()) {
    return spec_or.status();
  }
  const TruckProgramSpec& spec = *spec_or;
  const truck::ProgramFactory make = [&spec](ByteStream& link, const Clock& clock,
                                             truck::RecordSink* sink) {
    return truck::TruckProgram::Create(spec.stack, spec.perception, link, clock, sink);
  };
  Result<truck::ReplayReport> report = truck::Replay(*reader, make);
  if (!report.ok()) {
    return Status(report.status().code(), path + ": " + report.status().message());
  }
  out.report = std::move(report).value();
  return out;
}

}  // namespace cyclops::sim
