#include "foxglove_services.hpp"

#include <nlohmann/json.hpp>

namespace cyclops::apps {
namespace {

using nlohmann::json;

std::string Schema(const json& properties, const char* description) {
  return json{{"type", "object"}, {"properties", properties}, {"description", description}}.dump();
}

Status Refused(const std::string& why) {
  return {StatusCode::kInvalidArgument, why};
}

}  // namespace

Result<std::string> SetTargetsService(CenterService& center, std::string_view request_json) {
  const json body = json::parse(request_json, nullptr, false);
  if (body.is_discarded() || !body.is_object()) {
    return Refused("the request is not a JSON object");
  }
  auto [speed, gap] = center.targets();
  for (const auto& [key, value] : body.items()) {
    if (key != "speed_mps" && key != "gap_m") {
      return Refused(key + ": unknown; speed_mps or gap_m");
    }
    if (!value.is_number()) {
      return Refused(key + ": not a number");
    }
    (key == "speed_mps" ? speed : gap) = value.get<double>();
  }
  if (const Status s = center.SetTargets(speed, gap); !s.ok()) {
    return s;
  }
  return json{{"speed_mps", speed}, {"gap_m", gap}}.dump();
}

void AddCenterServices(comms::viewer::FoxgloveServer& server, CenterService& center) {
  const std::string targets =
      Schema({{"speed_mps", {{"type", "number"}, {"description", "target speed, m/s"}}},
              {"gap_m", {{"type", "number"}, {"description", "target gap, m"}}}},
             "the platoon's targets (either may be left out)");
  const std::string estop_state = Schema(
      {{"emergency_stop", {{"type", "boolean"}, {"description", "the centre sends the e-stop"}}}},
      "the e-stop as the centre now sends it");
  const std::string empty = Schema(json::object(), "nothing");
  server.AddService(
      {"/center/set_targets", "cyclops.SetTargets", "cyclops.SetTargets_Request", targets,
       "cyclops.SetTargets_Response", targets},
      [&center](std::string_view request) { return SetTargetsService(center, request); });
  server.AddService({"/center/estop", "cyclops.EmergencyStop", "cyclops.EmergencyStop_Request",
                     empty, "cyclops.EmergencyStop_Response", estop_state},
                    [&center](std::string_view) -> Result<std::string> {
                      center.EmergencyStop();
                      return std::string(R"({"emergency_stop":true})");
                    });
  server.AddService(
      {"/center/clear", "cyclops.ClearEmergencyStop", "cyclops.ClearEmergencyStop_Request", empty,
       "cyclops.ClearEmergencyStop_Response", estop_state},
      [&center](std::string_view) -> Result<std::string> {
        center.Clear();
        return std::string(R"({"emergency_stop":false})");
      });
}

}  // namespace cyclops::apps
