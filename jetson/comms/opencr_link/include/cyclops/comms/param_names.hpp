#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "link.pb.h"

namespace cyclops::comms {

// The name a parameter goes by in tools and config files: its ParamId without the PARAM_
// prefix, in lower case ("speed_kp", "servo_center_us").
std::string ParamName(cyclops_link_ParamId id);
std::optional<cyclops_link_ParamId> ParamIdFromName(std::string_view name);
std::vector<cyclops_link_ParamId> AllParamIds();

}  // namespace cyclops::comms
