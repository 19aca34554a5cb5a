#include "cyclops/comms/viewer/platoon_channels.hpp"

#include <cctype>
#include <nlohmann/json.hpp>

#include "json_schema.hpp"
#include "json_time.hpp"

namespace cyclops::comms::viewer {
namespace {

using nlohmann::json;
namespace s = schema;

ChannelSpec Channel(std::string topic, const char* schema_name, const std::string& schema_text) {
  ChannelSpec c;
  c.topic = std::move(topic);
  c.schema_name = schema_name;
  c.schema = schema_text;
  return c;
}

json Faults(const char* description) {
  return s::ArrayOf(s::String("a fault: lane_lost, trailer_lost, predecessor_lost, "
                              "firmware_link, center_lost, platoon_stop, emergency_stop, "
                              "camera_unhealthy, obstacle, lidar_lost, speed_mismatch, "
                              "shutdown, v2v_lossy, v2v_late"),
                    description);
}

json ModeField(const char* description) {
  json m = s::String(description);
  m["enum"] = {"NORMAL", "DEGRADED", "SAFE_STOP", "EMERGENCY_STOP"};
  return m;
}

json Optional(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

const std::string& TruckStateSchema() {
  static const std::string text = s::Text(
      s::Object(
          {{"timestamp", s::Time("when the truck's control cycle ran")},
           {"truck", s::String("LV, FV1, FV2")},
           {"truck_id", s::Integer("0 for the leader")},
           {"sequence", s::Integer("+1 per state from this truck")},
           {"mode", ModeField("the supervisor's mode")},
           {"faults", Faults("every fault active now")},
           {"cause", Faults("the faults behind the mode (latched until the mode ends)")},
           {"speed_mps", s::Number("measured speed (wheel encoder), m/s")},
           {"reference_mps",
            s::Number("the saturated reference speed the truck drives to (paper eq. 8), m/s")},
           {"gap_m", s::NumberOrNull("lidar to the preceding trailer's rear face, m; null for "
                                     "the leader")},
           {"gap_reference_m",
            s::NumberOrNull("the gap it keeps now (the target, widened while V2V is lost), m; "
                            "null for the leader")},
           {"lane_offset_m",
            s::NumberOrNull("the truck's estimated offset from its lane centre at the rear "
                            "axle, left positive, m: its lateral error; null while it has no "
                            "fresh lane estimate")},
           {"lane_keeping_error_m",
            s::NumberOrNull("the lane-keeping law's error e = e_L - L·tan θ (paper eq. 10), "
                            "which it steers on: preview offset and heading mixed, not an "
                            "offset, m; null while lane keeping does not steer")},
           {"target_speed_mps", s::Number("the centre's target speed as relayed, m/s")},
           {"target_gap_m", s::Number("the centre's target gap as relayed, m")},
           {"path_curvature_per_m", s::Number("the curvature it drives, left positive, 1/m")},
           {"stop_platoon", s::Boolean("this truck asks the platoon to stop")}},
          "One truck's state, as it publishes it on the platoon network"),
      "cyclops.TruckState");
  return text;
}

const std::string& PlatoonEventSchema() {
  static const std::string text =
      s::Text(s::Object({{"timestamp", s::Time("when the mode changed")},
                         {"truck", s::String("LV, FV1, FV2")},
                         {"truck_id", s::Integer("0 for the leader")},
                         {"mode", ModeField("the new mode")},
                         {"previous_mode", ModeField("the mode before")},
                         {"faults", Faults("the faults active then")},
                         {"cause", Faults("the faults behind the new mode")},
                         {"text", s::String("the supervisor's words")}},
                        "A truck's mode change (the simplex supervisor's event)"),
              "cyclops.PlatoonEvent");
  return text;
}

const std::string& CenterCommandSchema() {
  static const std::string text =
      s::Text(s::Object({{"timestamp", s::Time("when the centre sent it")},
                         {"sequence", s::Integer("+1 per command")},
                         {"target_speed_mps", s::Number("the platoon's target speed, m/s")},
                         {"target_gap_m", s::Number("the platoon's target gap, m")},
                         {"emergency_stop", s::Boolean("the platoon's e-stop")},
                         {"clear_emergency_stop", s::Boolean("clears it")}},
                        "The control centre's command to the platoon"),
              "cyclops.CenterCommand");
  return text;
}

const std::string& CenterStatusSchema() {
  static const std::string text = [] {
    const json truck =
        s::Object({{"truck", s::String("LV, FV1, FV2")},
                   {"truck_id", s::Integer("0 for the leader")},
                   {"age_s", s::Number("since its last state, s")},
                   {"stale", s::Boolean("unheard for longer than the centre's stale_after_s")},
                   {"latency_ms", s::Number("its last state's age on arrival, ms")},
                   {"samples", s::Integer("states received")},
                   {"missing", s::Integer("states lost (sequence gaps)")}},
                  "what the centre hears of a truck");
    return s::Text(
        s::Object({{"timestamp", s::Time("the centre's clock")},
                   {"targets", s::Object({{"speed_mps", s::Number("target speed, m/s")},
                                          {"gap_m", s::Number("target gap, m")}},
                                         "the targets it sends")},
                   {"emergency_stop", s::Boolean("it is sending the e-stop")},
                   {"authenticated", s::Boolean("it shows only signed truck states")},
                   {"unauthenticated_states", s::Integer("states refused as not authentic")},
                   {"trucks", s::ArrayOf(truck, "every truck it has heard")}},
                  "The control centre's view of the platoon"),
        "cyclops.CenterStatus");
  }();
  return text;
}

}  // namespace

std::string TruckFrame(std::string_view truck_name) {
  std::string frame;
  for (const char c : truck_name) {
    frame += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return frame;
}

std::string TruckTopic(std::string_view truck_name, std::string_view leaf) {
  return "/" + TruckFrame(truck_name) + "/" + std::string(leaf);
}

ChannelSpec TruckStateChannel(std::string topic) {
  return Channel(std::move(topic), "cyclops.TruckState", TruckStateSchema());
}
ChannelSpec PlatoonEventChannel(std::string topic) {
  return Channel(std::move(topic), "cyclops.PlatoonEvent", PlatoonEventSchema());
}
ChannelSpec CenterCommandChannel(std::string topic) {
  return Channel(std::move(topic), "cyclops.CenterCommand", CenterCommandSchema());
}
ChannelSpec CenterStatusChannel(std::string topic) {
  return Channel(std::move(topic), "cyclops.CenterStatus", CenterStatusSchema());
}

Rgba ModeColour(const std::optional<Mode>& mode) {
  constexpr Rgba kUnknown{0.55, 0.55, 0.55, 1.0};
  if (!mode) {
    return kUnknown;
  }
  switch (*mode) {
    case Mode::kNormal:
      return {0.18, 0.75, 0.35, 1.0};
    case Mode::kDegraded:
      return {0.95, 0.75, 0.1, 1.0};
    case Mode::kSafeStop:
      return {0.95, 0.5, 0.1, 1.0};
    case Mode::kEmergencyStop:
      return {0.9, 0.15, 0.15, 1.0};
  }
  return kUnknown;
}

SceneEntity TruckEntity(const std::string& truck_name, const std::optional<Mode>& mode,
                        const BodyBox& tractor, const BodyBox& trailer, double trailer_height_m) {
  // The trailer's body rides above its wheels; the cab is lower.
  constexpr double kTrailerFloorM = 0.06;
  constexpr double kCabBottomM = 0.02;
  constexpr double kCabTopM = 0.2;
  const Rgba colour = ModeColour(mode);
  const auto cube = [&](const BodyBox& b, double bottom_m, double top_m) {
    return SceneCube{{b.x_m, b.y_m, b.heading_rad}, b.length_m, b.width_m, top_m - bottom_m,
                     0.5 * (bottom_m + top_m),      colour};
  };
  const std::string mode_name = mode ? ToString(*mode) : "UNKNOWN";
  SceneEntity e;
  e.id = truck_name;
  e.cubes = {cube(trailer, kTrailerFloorM, kTrailerFloorM + trailer_height_m),
             cube(tractor, kCabBottomM, kCabTopM)};
  e.texts = {{{tractor.x_m, tractor.y_m, 0.0},
              0.35,
              truck_name + " " + mode_name,
              14.0,
              {1.0, 1.0, 1.0, 1.0}}};
  e.metadata = {{"truck", truck_name}, {"mode", mode_name}};
  return e;
}

std::vector<std::string> FaultList(std::uint32_t faults) {
  std::vector<std::string> out;
  const std::string names = FaultNames(faults);
  std::size_t from = 0;
  while (from < names.size()) {
    const std::size_t bar = names.find('|', from);
    const std::size_t to = bar == std::string::npos ? names.size() : bar;
    out.emplace_back(names.substr(from, to - from));
    from = to + 1;
  }
  return out;
}

std::string EncodeTruckState(const PlatoonState& st, std::string_view truck_name,
                             std::int64_t stamp_ns) {
  const bool leader = st.truck_id == 0;
  return json{{"timestamp", JsonTime(stamp_ns)},
              {"truck", truck_name},
              {"truck_id", st.truck_id},
              {"sequence", st.sequence},
              {"mode", ToString(st.mode)},
              {"faults", FaultList(st.faults)},
              {"cause", FaultList(st.cause)},
              {"speed_mps", st.speed_mps},
              {"reference_mps", st.reference_mps},
              {"gap_m", leader ? json(nullptr) : json(st.gap_m)},
              {"gap_reference_m", leader ? json(nullptr) : json(st.gap_reference_m)},
              {"lane_offset_m", Optional(st.lane_offset_m)},
              {"lane_keeping_error_m", Optional(st.lane_keeping_error_m)},
              {"target_speed_mps", st.target_speed_mps},
              {"target_gap_m", st.target_gap_m},
              {"path_curvature_per_m", st.path_curvature_per_m},
              {"stop_platoon", st.stop_platoon}}
      .dump();
}

std::string EncodePlatoonEvent(const PlatoonEventRecord& e, std::int64_t stamp_ns) {
  return json{{"timestamp", JsonTime(stamp_ns)},
              {"truck", e.truck},
              {"truck_id", e.truck_id},
              {"mode", ToString(e.mode)},
              {"previous_mode", ToString(e.previous_mode)},
              {"faults", FaultList(e.faults)},
              {"cause", FaultList(e.cause)},
              {"text", e.text}}
      .dump();
}

std::string EncodeCenterCommand(const CenterCommand& c, std::int64_t stamp_ns) {
  return json{
      {"timestamp", JsonTime(stamp_ns)},        {"sequence", c.sequence},
      {"target_speed_mps", c.target_speed_mps}, {"target_gap_m", c.target_gap_m},
      {"emergency_stop", c.emergency_stop},     {"clear_emergency_stop", c.clear_emergency_stop}}
      .dump();
}

std::string EncodeCenterStatus(const CenterStatusRecord& st, std::int64_t stamp_ns) {
  json trucks = json::array();
  for (const CenterTruckView& t : st.trucks) {
    trucks.push_back({{"truck", t.truck},
                      {"truck_id", t.truck_id},
                      {"age_s", t.age_s},
                      {"stale", t.stale},
                      {"latency_ms", t.latency_ms},
                      {"samples", t.samples},
                      {"missing", t.missing}});
  }
  return json{{"timestamp", JsonTime(stamp_ns)},
              {"targets", {{"speed_mps", st.target_speed_mps}, {"gap_m", st.target_gap_m}}},
              {"emergency_stop", st.emergency_stop},
              {"authenticated", st.authenticated},
              {"unauthenticated_states", st.unauthenticated_states},
              {"trucks", std::move(trucks)}}
      .dump();
}

}  // namespace cyclops::comms::viewer
