#pragma once

// How the lane detector keeps the preceding trailer out of its view (lane_detector.hpp): its
// own header, so that a configuration (a truck's, a scenario's) names a mode without OpenCV.

#include <string_view>

#include "cyclops/common/status.hpp"

namespace cyclops::perception {

enum class RoiMode { kStatic, kRows, kWedge };

// "static", "rows" or "wedge": the names configurations use.
const char* ToString(RoiMode mode);
// The mode a configuration names; an unknown name is refused, naming it and the choices.
Result<RoiMode> ParseRoiMode(std::string_view name);

}  // namespace cyclops::perception
