#include "center_viewer.hpp"

namespace cyclops::apps {

namespace viewer = comms::viewer;
using comms::platoon::TruckName;

using viewer::TruckFrame;

CenterViewer::CenterViewer(viewer::ViewerSink& sink,
                           const std::optional<viewer::SceneEntity>& track)
    : sink_(sink),
      track_(sink.AddChannel(viewer::SceneUpdateChannel("/track", true))),
      scene_(sink.AddChannel(viewer::SceneUpdateChannel("/trucks"))),
      tf_(sink.AddChannel(viewer::FrameTransformChannel("/tf"))),
      events_(sink.AddChannel(viewer::PlatoonEventChannel("/events"))),
      command_(sink.AddChannel(viewer::CenterCommandChannel("/center/command"))),
      status_(sink.AddChannel(viewer::CenterStatusChannel("/center/status"))) {
  if (track) {
    Write(track_, 0, viewer::EncodeSceneUpdate(0, std::span(&*track, 1)));
  }
}

void CenterViewer::Write(viewer::ChannelId channel, std::int64_t stamp_ns,
                         const std::string& bytes) {
  sink_.Write(channel, stamp_ns, stamp_ns,
              std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
}

CenterViewer::Truck& CenterViewer::TruckOf(std::uint32_t truck_id) {
  Truck& t = trucks_[truck_id];
  if (t.state == 0) {
    // A truck's channels appear when it is first heard: the server advertises them then.
    const std::string name = TruckName(truck_id);
    t.state = sink_.AddChannel(viewer::TruckStateChannel(viewer::TruckTopic(name, "state")));
    t.lane_picture =
        sink_.AddChannel(viewer::CompressedImageChannel(viewer::TruckTopic(name, "camera/lane")));
  }
  return t;
}

void CenterViewer::OnState(const PlatoonState& state, std::int64_t stamp_ns) {
  Truck& t = TruckOf(state.truck_id);
  t.mode = state.mode;
  Write(t.state, stamp_ns, viewer::EncodeTruckState(state, TruckName(state.truck_id), stamp_ns));
}

void CenterViewer::OnEvent(const comms::platoon::WireEvent& e) {
  const auto mode = comms::platoon::ModeFromWire(e.mode);
  const auto previous = comms::platoon::ModeFromWire(e.previous_mode);
  if (!mode.ok() || !previous.ok()) {
    return;  // not a mode any truck has: nothing a viewer could show
  }
  viewer::PlatoonEventRecord r;
  r.truck = TruckName(e.truck_id);
  r.truck_id = e.truck_id;
  r.mode = *mode;
  r.previous_mode = *previous;
  r.faults = e.faults;
  r.cause = e.cause;
  r.text = comms::platoon::WireString(e.text, sizeof e.text);
  Write(events_, e.stamp_ns, viewer::EncodePlatoonEvent(r, e.stamp_ns));
}

void CenterViewer::OnPose(const comms::platoon::WirePose& p) {
  TruckOf(p.truck_id).pose = p;
  const std::string frame = TruckFrame(TruckName(p.truck_id));
  Write(tf_, p.stamp_ns,
        viewer::EncodeFrameTransform(p.stamp_ns, "world", frame,
                                     {p.rear_axle_x_m, p.rear_axle_y_m, p.tractor_heading_rad}));
}

void CenterViewer::WriteScene(std::int64_t stamp_ns) {
  std::vector<viewer::SceneEntity> entities;
  for (const auto& [id, t] : trucks_) {
    if (!t.pose) {
      continue;
    }
    const comms::platoon::WirePose& p = *t.pose;
    entities.push_back(viewer::TruckEntity(TruckName(id), t.mode,
                                           {p.tractor_x_m, p.tractor_y_m, p.tractor_heading_rad,
                                            p.tractor_length_m, p.tractor_width_m},
                                           {p.trailer_x_m, p.trailer_y_m, p.trailer_heading_rad,
                                            p.trailer_length_m, p.trailer_width_m},
                                           TruckGeometry{}.trailer_height_m));
  }
  if (!entities.empty()) {
    Write(scene_, stamp_ns, viewer::EncodeSceneUpdate(stamp_ns, entities));
  }
}

void CenterViewer::OnPreview(const comms::platoon::CameraPreview& preview) {
  const Truck& t = TruckOf(preview.truck_id);
  Write(t.lane_picture, preview.stamp_ns,
        viewer::EncodeCompressedImage(preview.stamp_ns,
                                      TruckFrame(TruckName(preview.truck_id)) + "/camera", "jpeg",
                                      preview.jpeg));
}

void CenterViewer::OnCommand(const CenterCommand& command, std::int64_t stamp_ns) {
  Write(command_, stamp_ns, viewer::EncodeCenterCommand(command, stamp_ns));
}

void CenterViewer::OnStatus(const viewer::CenterStatusRecord& status, std::int64_t stamp_ns) {
  Write(status_, stamp_ns, viewer::EncodeCenterStatus(status, stamp_ns));
}

}  // namespace cyclops::apps
