#pragma once

// cyclops-truck --replay: a recording replayed offline through the same perception and control,
// every output checked bit for bit; and the configuration files a recording names.

#include <string>

#include "cyclops/common/status.hpp"
#include "cyclops/truck/recording.hpp"
#include "exit_code.hpp"
#include "truck_config.hpp"

namespace cyclops::apps {

// The configuration files and their CRCs, as a recording's metadata names them.
Result<truck::RecordingMetadata> ConfigFiles(const TruckProgramConfig& config);

// kOk: every output reproduced; kReplayDiverged; kBadConfiguration: a recording or a
// configuration that does not fit. Says which on stdout or stderr.
ExitCode ReplayCommand(const std::string& path, const TruckProgramConfig& config);

}  // namespace cyclops::apps
