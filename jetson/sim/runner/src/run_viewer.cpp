#include "run_viewer.hpp"

#include <cmath>

#include "cyclops/comms/viewer/foxglove_messages.hpp"
#include "cyclops/comms/viewer/platoon_channels.hpp"
#include "cyclops/sim/camera_renderer.hpp"
#include "cyclops/sim/track_scene.hpp"

namespace cyclops::sim {
namespace {

namespace viewer = comms::viewer;

std::int64_t Ns(double t_s) {
  return std::llround(t_s * 1e9);
}

}  // namespace

RunViewer::RunViewer(const Scenario& scenario, const World& world, viewer::ViewerSink& sink,
                     const ViewerOptions& options)
    : scenario_(scenario),
      world_(world),
      options_(options),
      writer_(sink, options.queue_limit, options.jpeg_quality),
      track_(writer_.AddChannel(viewer::SceneUpdateChannel("/track", true))),
      scene_(writer_.AddChannel(viewer::SceneUpdateChannel("/trucks"))),
      tf_(writer_.AddChannel(viewer::FrameTransformChannel("/tf"))),
      events_(writer_.AddChannel(viewer::PlatoonEventChannel("/events"))),
      command_(writer_.AddChannel(viewer::CenterCommandChannel("/center/command"))) {
  trucks_.reserve(scenario.trucks.size());
  for (std::size_t i = 0; i < scenario.trucks.size(); ++i) {
    TruckViewerSetup setup;
    setup.name = scenario.trucks[i].name;
    setup.lidar_forward_m = world.truck(i).spec().geometry.lidar_forward_m;
    setup.camera = scenario.camera.render;
    setup.lane_picture = scenario.perception.mode == PerceptionMode::kSensors;
    setup.camera_hz = options.camera_hz;
    setup.lane_picture_scale = options.lane_picture_scale;
    trucks_.emplace_back(writer_, events_, setup);
  }
  WriteTrack();
}

void RunViewer::WriteTrack() {
  const viewer::SceneEntity track = TrackScene(world_.track());
  writer_.Message(track_, 0, viewer::EncodeSceneUpdate(0, std::span(&track, 1)));
}

void RunViewer::OnState(std::size_t truck, double t_s, const PlatoonState& state) {
  trucks_[truck].OnState(Ns(t_s), state);
}

void RunViewer::OnCommand(double t_s, const CenterCommand& command) {
  writer_.Message(command_, Ns(t_s), viewer::EncodeCenterCommand(command, Ns(t_s)));
}

void RunViewer::OnScan(std::size_t truck, double completed_s, const LidarScan& scan) {
  if (completed_s < 0.0) {
    return;  // the lidar spun up before the run began (the world's clock starts at 1 s)
  }
  trucks_[truck].OnScan(Ns(completed_s), 0.0, scan.angle_step_rad, scan.ranges_m);
}

void RunViewer::OnFrame(std::size_t truck, double t_s, const cv::Mat& frame,
                        const truck::TruckPerception* perception) {
  trucks_[truck].OnFrame(
      t_s, Ns(t_s), frame,
      perception != nullptr ? perception->CaptureLaneOverlay(frame) : std::nullopt,
      perception != nullptr ? perception->lane_view() : nullptr);
}

void RunViewer::OnWorld(double t_s) {
  if (t_s < next_scene_s_) {
    return;
  }
  next_scene_s_ = t_s + 1.0 / options_.scene_hz - 1e-9;
  const std::int64_t ns = Ns(t_s);
  // Copied here, encoded on the writer's worker.
  std::vector<viewer::SceneEntity> entities;
  const auto body = [](const Box2& b) {
    return viewer::BodyBox{b.centre.x_m, b.centre.y_m, b.heading_rad, b.length_m, b.width_m};
  };
  for (std::size_t i = 0; i < world_.size(); ++i) {
    const SimTruck& t = world_.truck(i);
    const std::string& name = scenario_.trucks[i].name;
    const std::string frame = viewer::TruckFrame(name);
    const TractorTrailerState& s = t.state();
    const Vec2 axle = t.body().TrailerAxle(s);
    writer_.Deferred(
        tf_, ns,
        [ns, frame,
         pose = viewer::PlanarPose{s.rear_axle.x_m, s.rear_axle.y_m, s.tractor_heading_rad}] {
          return viewer::EncodeFrameTransform(ns, "world", frame, pose);
        });
    writer_.Deferred(tf_, ns,
                     [ns, child = frame + "/trailer",
                      pose = viewer::PlanarPose{axle.x_m, axle.y_m, s.trailer_heading_rad}] {
                       return viewer::EncodeFrameTransform(ns, "world", child, pose);
                     });
    entities.push_back(viewer::TruckEntity(name, trucks_[i].mode(), body(t.body().TractorBox(s)),
                                           body(t.body().TrailerBox(s)),
                                           t.spec().geometry.trailer_height_m));
  }
  std::vector<SceneBox> obstacles;
  world_.AppendObstacleSceneBoxes(obstacles);
  if (!obstacles.empty()) {
    viewer::SceneEntity e{"obstacles", "world", {}, {}, {}, {}};
    for (const SceneBox& b : obstacles) {
      e.cubes.push_back({{b.centre.x_m, b.centre.y_m, b.heading_rad},
                         b.length_m,
                         b.width_m,
                         b.top_m - b.bottom_m,
                         0.5 * (b.top_m + b.bottom_m),
                         {0.6, 0.3, 0.8, 1.0}});
    }
    entities.push_back(std::move(e));
  }
  writer_.Deferred(scene_, ns, [ns, entities = std::move(entities)] {
    return viewer::EncodeSceneUpdate(ns, entities);
  });
}

}  // namespace cyclops::sim
