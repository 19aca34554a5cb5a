#pragma once

// What the control centre hears, on the viewers' channels (docs/viewers.md), for its live
// Foxglove server: every truck's state and events as they arrive, where the trucks are (from
// whatever publishes their poses) as transforms and boxes coloured by mode, their cameras' lane
// pictures, the centre's own commands and its view of the platoon. The same channels and
// schemas as a simulated run's MCAP file, so that one Foxglove layout shows both.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "cyclops/comms/platoon/wire.hpp"
#include "cyclops/comms/viewer/foxglove_messages.hpp"
#include "cyclops/comms/viewer/platoon_channels.hpp"
#include "cyclops/comms/viewer/viewer_sink.hpp"
#include "cyclops/interfaces/truck_geometry.hpp"

namespace cyclops::apps {

class CenterViewer {
 public:
  // `track`: the track's lines, when the centre was given its file; written once, latched.
  CenterViewer(comms::viewer::ViewerSink& sink,
               const std::optional<comms::viewer::SceneEntity>& track);

  void OnState(const PlatoonState& state, std::int64_t stamp_ns);
  void OnEvent(const comms::platoon::WireEvent& event);
  // Every pose of a batch, then one scene of every truck last seen.
  void OnPose(const comms::platoon::WirePose& pose);
  void OnPreview(const comms::platoon::CameraPreview& preview);
  void OnCommand(const CenterCommand& command, std::int64_t stamp_ns);
  void OnStatus(const comms::viewer::CenterStatusRecord& status, std::int64_t stamp_ns);
  // After a batch of poses: the scene of every truck where it was last seen.
  void WriteScene(std::int64_t stamp_ns);

 private:
  struct Truck {
    comms::viewer::ChannelId state = 0;
    comms::viewer::ChannelId lane_picture = 0;
    std::optional<Mode> mode;
    std::optional<comms::platoon::WirePose> pose;
  };
  Truck& TruckOf(std::uint32_t truck_id);
  void Write(comms::viewer::ChannelId channel, std::int64_t stamp_ns, const std::string& bytes);

  comms::viewer::ViewerSink& sink_;
  comms::viewer::ChannelId track_;
  comms::viewer::ChannelId scene_;
  comms::viewer::ChannelId tf_;
  comms::viewer::ChannelId events_;
  comms::viewer::ChannelId command_;
  comms::viewer::ChannelId status_;
  std::map<std::uint32_t, Truck> trucks_;
};

}  // namespace cyclops::apps
