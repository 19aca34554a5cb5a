#pragma once

// Every module's parameters from one `params:` mapping, one section per module:
//
//   params:
//     lane_keeping: {lookback_m: 1.2}
//     gap_controller: {kp_per_s: 0.6}
//     lidar_tracker: {sector_half_angle_deg: 35}
//
// A missing section or key keeps the value in force; an unknown section or key, or a value out
// of range, is refused with the file, the key and the reason. The section names and keys are
// the modules' spec tables' (docs/params.md, which WriteParamsMarkdown writes).

#include <iosfwd>

#include "cyclops/common/config.hpp"
#include "cyclops/common/status.hpp"
#include "cyclops/truck/truck_perception.hpp"
#include "cyclops/truck/truck_stack.hpp"

namespace cyclops::truck {

// Reads `params` (the mapping under the `params:` key) over the values in `stack` and
// `perception`. `swept_path` applies to a truck that has one (the leader) and is otherwise read
// for its errors only.
Status LoadModuleParams(const ConfigNode& params, TruckStackConfig& stack,
                        TruckPerceptionConfig& perception);

// The values in force as a `params:` mapping that LoadModuleParams reads back.
void WriteModuleParams(std::ostream& out, const TruckStackConfig& stack,
                       const TruckPerceptionConfig& perception);

// docs/params.md: every section's table with its defaults.
void WriteParamsMarkdown(std::ostream& out);

}  // namespace cyclops::truck
