#pragma once

// The centre's commands as Foxglove services (JSON in, JSON out), for an operator in Foxglove
// or on the dashboard:
//   /center/set_targets  {"speed_mps"?: x, "gap_m"?: y} -> {"speed_mps", "gap_m"}
//   /center/estop        {}                              -> {"emergency_stop": true}
//   /center/clear        {}                              -> {"emergency_stop": false}
// A refused request (bad JSON, an unknown key, a target out of range) fails the call with the
// reason, and nothing changes.

#include "center_service.hpp"
#include "cyclops/comms/viewer/foxglove_server.hpp"

namespace cyclops::apps {

void AddCenterServices(comms::viewer::FoxgloveServer& server, CenterService& center);

// The handlers themselves, for tests: the response's JSON or the reason for refusing.
Result<std::string> SetTargetsService(CenterService& center, std::string_view request_json);

}  // namespace cyclops::apps
