#include "replay_command.hpp"

#include <cstdio>
#include <filesystem>

#include "cyclops/truck/replay.hpp"
#include "cyclops/truck/truck_program.hpp"

namespace cyclops::apps {

Result<truck::RecordingMetadata> ConfigFiles(const TruckProgramConfig& config) {
  truck::RecordingMetadata files;
  for (std::size_t i = 0; i < config.files.size(); ++i) {
    const Result<std::uint32_t> crc = truck::FileCrc32(config.files[i]);
    if (!crc.ok()) {
      return crc.status();
    }
    files.emplace_back(
        "file" + std::to_string(i),
        std::filesystem::absolute(config.files[i]).string() + " " + std::to_string(*crc));
  }
  return files;
}

ExitCode ReplayCommand(const std::string& path, const TruckProgramConfig& config) {
  Result<truck::RecordingReader> reader = truck::RecordingReader::Open(path);
  if (!reader.ok()) {
    std::fprintf(stderr, "cyclops-truck: %s\n", reader.status().message().c_str());
    return ExitCode::kBadConfiguration;
  }
  if (reader->Meta("origin") != "cyclops-truck") {
    std::fprintf(stderr, "cyclops-truck: %s: not a cyclops-truck recording\n", path.c_str());
    return ExitCode::kBadConfiguration;
  }
  const Result<truck::RecordingMetadata> files = ConfigFiles(config);
  if (!files.ok()) {
    std::fprintf(stderr, "cyclops-truck: %s\n", files.status().message().c_str());
    return ExitCode::kBadConfiguration;
  }
  for (const auto& [key, value] : *files) {
    if (reader->Meta(key) != value) {
      std::fprintf(stderr,
                   "cyclops-truck: %s: recorded with %s, not %s: a replay would run another "
                   "program\n",
                   path.c_str(), reader->Meta(key).c_str(), value.c_str());
      return ExitCode::kBadConfiguration;
    }
  }
  const truck::ProgramFactory make = [&config](ByteStream& link, const Clock& clock,
                                               truck::RecordSink* sink) {
    return truck::TruckProgram::Create(config.stack, config.perception, link, clock, sink);
  };
  const Result<truck::ReplayReport> r = truck::Replay(*reader, make);
  if (!r.ok()) {
    std::fprintf(stderr, "cyclops-truck: %s: %s\n", path.c_str(), r.status().message().c_str());
    return ExitCode::kBadConfiguration;
  }
  std::printf("%s: %llu inputs (%llu frames, %llu scans, %llu control cycles)", path.c_str(),
              static_cast<unsigned long long>(r->inputs),
              static_cast<unsigned long long>(r->frames), static_cast<unsigned long long>(r->scans),
              static_cast<unsigned long long>(r->control_steps));
  if (!r->identical) {
    std::printf("; DIVERGED after %llu identical outputs: %s\n",
                static_cast<unsigned long long>(r->outputs_compared), r->divergence.c_str());
    return ExitCode::kReplayDiverged;
  }
  std::printf("; bit-exact: %llu outputs identical%s\n",
              static_cast<unsigned long long>(r->outputs_compared),
              r->truncated ? " (the recording ends in a torn record)" : "");
  return ExitCode::kOk;
}

}  // namespace cyclops::apps
