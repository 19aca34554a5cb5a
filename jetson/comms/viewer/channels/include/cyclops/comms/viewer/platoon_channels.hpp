#pragma once

// Cyclops's own channels, JSON with a JSON Schema each, named and documented so that a viewer
// shows what each number means: a truck's state, the platoon's events (mode changes with their
// causes), the centre's command and the centre's view of the platoon. The same encoders feed a
// run's MCAP file and the live Foxglove server (docs/viewers.md lists every channel).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cyclops/comms/viewer/foxglove_messages.hpp"
#include "cyclops/comms/viewer/viewer_sink.hpp"
#include "cyclops/interfaces/messages.hpp"
#include "cyclops/interfaces/modes.hpp"

namespace cyclops::comms::viewer {

// A truck's frame: its name in lower case ("lv", "fv1"), also its topics' prefix
// (TruckTopic("FV1", "state") is "/fv1/state").
std::string TruckFrame(std::string_view truck_name);
std::string TruckTopic(std::string_view truck_name, std::string_view leaf);

ChannelSpec TruckStateChannel(std::string topic);
ChannelSpec PlatoonEventChannel(std::string topic);
ChannelSpec CenterCommandChannel(std::string topic);
ChannelSpec CenterStatusChannel(std::string topic);

// `stamp_ns`: when the state was true (the run's time, or the sender's wall clock).
std::string EncodeTruckState(const PlatoonState& state, std::string_view truck_name,
                             std::int64_t stamp_ns);

struct PlatoonEventRecord {
  std::string truck;
  std::uint32_t truck_id = 0;
  Mode mode = Mode::kNormal;
  Mode previous_mode = Mode::kNormal;
  std::uint32_t faults = kFaultNone;
  std::uint32_t cause = kFaultNone;
  std::string text;
};
std::string EncodePlatoonEvent(const PlatoonEventRecord& event, std::int64_t stamp_ns);

std::string EncodeCenterCommand(const CenterCommand& command, std::int64_t stamp_ns);

struct CenterTruckView {
  std::string truck;
  std::uint32_t truck_id = 0;
  double age_s = 0.0;
  bool stale = false;
  double latency_ms = 0.0;
  std::uint64_t samples = 0;
  std::uint64_t missing = 0;
};
struct CenterStatusRecord {
  double target_speed_mps = 0.0;
  double target_gap_m = 0.0;
  bool emergency_stop = false;
  bool authenticated = false;
  std::uint64_t unauthenticated_states = 0;
  std::vector<CenterTruckView> trucks;
};
std::string EncodeCenterStatus(const CenterStatusRecord& status, std::int64_t stamp_ns);

// A truck in the 3D scene (/trucks): its tractor and trailer as boxes coloured by its mode
// (none: no program, shown grey), with a label. Both the simulator's truth and the centre's
// poses draw a truck so.
struct BodyBox {
  double x_m = 0.0;  // the footprint's centre
  double y_m = 0.0;
  double heading_rad = 0.0;
  double length_m = 0.0;
  double width_m = 0.0;
};
Rgba ModeColour(const std::optional<Mode>& mode);
SceneEntity TruckEntity(const std::string& truck_name, const std::optional<Mode>& mode,
                        const BodyBox& tractor, const BodyBox& trailer, double trailer_height_m);

// Fault bits as names ("lane_lost", ...), for a JSON array.
std::vector<std::string> FaultList(std::uint32_t faults);

}  // namespace cyclops::comms::viewer
