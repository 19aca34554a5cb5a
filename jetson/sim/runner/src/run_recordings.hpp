#pragma once

// A run's recordings (RunOptions::record_dir): one file per truck, which its program writes
// through, named by RecordingPath and describing the scenario and the truck it holds.

#include <memory>
#include <string>
#include <vector>

#include "cyclops/common/status.hpp"
#include "cyclops/sim/scenario.hpp"
#include "cyclops/truck/file_record_sink.hpp"

namespace cyclops::sim {

using RecordSinks = std::vector<std::unique_ptr<truck::FileRecordSink>>;

// Each truck's recording in `dir` (made if missing), in the scenario's order.
Result<RecordSinks> OpenRecordings(const Scenario& scenario, const std::string& dir);

}  // namespace cyclops::sim
