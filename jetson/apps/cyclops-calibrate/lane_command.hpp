#pragma once

// `cyclops-calibrate lane`: the lane detector of a bird's-eye calibration file on photos.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace cyclops::tools {

struct LaneOptions {
  std::string calibration;
  std::vector<std::string> images;
  std::string out;
  double grid_m = 0.0;  // 0: a tenth of the view's length, rounded
};

void AddLaneCommand(CLI::App& app, LaneOptions& options);
// Exit code: 0 done (the summary says on how many photos a lane was found), 1 a failure
// (calibration, unreadable photo, output), 2 bad usage.
int LaneCommand(const LaneOptions& options);

}  // namespace cyclops::tools
