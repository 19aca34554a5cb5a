#pragma once

// The simulator's oval with its renderer, as ground truth for the lane detector's tests: a
// truck's camera frame at a pose relative to the inner lane, with a preceding trailer at a
// chosen gap, and the true preview error and heading error.

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "cyclops/interfaces/truck_geometry.hpp"
#include "cyclops/perception/birds_eye.hpp"
#include "cyclops/perception/lane_detector.hpp"
#include "cyclops/sim/camera_renderer.hpp"
#include "cyclops/sim/floor_texture.hpp"
#include "cyclops/sim/paint_map.hpp"
#include "cyclops/sim/track.hpp"

namespace cyclops::perception::testing {

inline BirdsEyeCalibration CalibrationFor(const sim::CameraConfig& camera) {
  BirdsEyeCalibration c;
  c.kind = BirdsEyeCalibration::Kind::kMount;
  c.intrinsics = camera.intrinsics;
  c.pose.forward_m = camera.mount.forward_m;
  c.pose.left_m = camera.mount.left_m;
  c.pose.height_m = camera.mount.height_m;
  c.pose.pitch_down_rad = camera.mount.pitch_down_rad;
  c.pose.yaw_rad = camera.mount.yaw_rad;
  c.pose.roll_rad = camera.mount.roll_rad;
  return c;
}

struct Truth {
  double preview_error_m;
  double heading_error_rad;
};

class SimScene {
 public:
  static constexpr double kLidarForwardM = TruckGeometry{}.lidar_forward_m;
  static constexpr double kTrailerLengthM = 0.89;

  explicit SimScene(sim::CameraConfig camera = {}, std::uint64_t seed = 7,
                    const sim::FloorLook& floor = {})
      : track_(
            sim::Track::Load(std::string(CYCLOPS_SOURCE_DIR) + "/config/tracks/k_track_oval.yaml")
                .value()),
        paint_(track_),
        floor_(paint_, floor, seed),
        camera_config_(camera),
        renderer_(camera, floor_, seed) {}

  const sim::Road& road() const { return track_.roads().front(); }
  const sim::Lane& lane() const { return *road().FindLane("inner"); }
  double lap_m() const { return road().length_m(); }

  // The truck's rear axle at arc length s, `offset_m` left of the lane centre, turned
  // `yaw_rad` from the lane's heading.
  Pose2 TruckAt(double s_m, double offset_m, double yaw_rad) const {
    const Pose2 centre = road().PoseAt(s_m);
    return {road().PointAt(s_m, lane().offset_m + offset_m), centre.heading_rad + yaw_rad};
  }

  // A trailer in the lane whose rear face stands `gap_m` ahead of the truck's lidar.
  std::vector<sim::SceneBox> TrailerAhead(double s_m, double gap_m) const {
    const double s_face = s_m + kLidarForwardM + gap_m;
    const double s_mid = s_face + 0.5 * kTrailerLengthM;
    const Pose2 mid = road().PoseAt(s_mid);
    return {{road().PointAt(s_mid, lane().offset_m), mid.heading_rad, kTrailerLengthM,
             TruckGeometry{}.trailer_width_m, 0.06, 0.245, 230.0}};
  }

  // The trailer's face centre in the truck's vehicle frame (off the lane's arc in a curve: the
  // box is straight).
  Occluder FaceSeenFrom(const Pose2& truck, double s_m, double gap_m) const {
    const sim::SceneBox box = TrailerAhead(s_m, gap_m).front();
    const Vec2 face = box.centre - 0.5 * box.length_m * UnitVector(box.heading_rad);
    const Vec2 d = face - truck.position;
    return {d.Dot(UnitVector(truck.heading_rad)), d.Dot(LeftNormal(truck.heading_rad)),
            TruckGeometry{}.trailer_width_m};
  }

  Truth TruthAt(const Pose2& truck, double preview_m) const {
    const Pose2 preview{truck.position + preview_m * UnitVector(truck.heading_rad),
                        truck.heading_rad};
    const sim::LanePoint p = road().LocateInLane(preview, lane());
    return {p.lateral_error_m, p.heading_error_rad};
  }

  const cv::Mat& Render(const Pose2& truck, const std::vector<sim::SceneBox>& boxes = {}) {
    renderer_.Render(truck, boxes, frame_);
    return frame_;
  }

  std::optional<Eigen::Vector2d> Project(const Pose2& truck, const Eigen::Vector3d& world) const {
    return renderer_.Project(truck, world);
  }
  const sim::CameraConfig& camera() const { return camera_config_; }
  BirdsEyeCalibration calibration() const { return CalibrationFor(camera_config_); }

 private:
  sim::Track track_;
  sim::PaintMap paint_;
  sim::FloorTexture floor_;
  sim::CameraConfig camera_config_;
  sim::CameraRenderer renderer_;
  cv::Mat frame_;
};

}  // namespace cyclops::perception::testing
