#pragma once

// `cyclops-sim replay`: a truck's recording from `cyclops-sim run --record` replayed through
// a fresh program built from the scenario the recording names (refused if that file changed
// since), with every output compared bit for bit (truck/replay.hpp).

#include <string>

#include "cyclops/common/status.hpp"
#include "cyclops/comms/viewer/viewer_sink.hpp"
#include "cyclops/sim/viewer_options.hpp"
#include "cyclops/truck/replay.hpp"

namespace cyclops::sim {

struct SimReplay {
  std::string scenario;
  std::string truck;
  truck::ReplayReport report;
};

// With `viewer`: the replayed truck's channels for the viewers (docs/viewers.md: its state and
// events, lidar scans, camera frames and lane pictures), stamped with the recording's times.
Result<SimReplay> ReplayRecording(const std::string& path,
                                  comms::viewer::ViewerSink* viewer = nullptr,
                                  const ViewerOptions& viewer_options = {});

}  // namespace cyclops::sim
