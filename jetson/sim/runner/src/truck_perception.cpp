#include "truck_perception.hpp"

namespace cyclops::sim {

Result<TruckPerception> TruckPerception::Create(const CameraConfig& camera,
                                                const LidarConfig& lidar, double lidar_forward_m,
                                                double preview_m, perception::RoiMode roi,
                                                bool health_gates_lane) {
  perception::BirdsEyeCalibration calibration;
  calibration.kind = perception::BirdsEyeCalibration::Kind::kMount;
  calibration.intrinsics = camera.intrinsics;
  calibration.pose = {camera.mount.forward_m,      camera.mount.left_m,  camera.mount.height_m,
                      camera.mount.pitch_down_rad, camera.mount.yaw_rad, camera.mount.roll_rad};
  calibration.lidar_forward_m = lidar_forward_m;
  Result<perception::BirdsEyeView> view = perception::BirdsEyeView::Create(calibration);
  if (!view.ok()) {
    return view.status();
  }
  perception::LaneDetectorParams params;
  params.preview_m = preview_m;
  params.roi_mode = roi;
  return TruckPerception(perception::LaneDetector(std::move(view).value(), params), lidar,
                         lidar_forward_m, health_gates_lane);
}

TruckPerception::TruckPerception(perception::LaneDetector lane, const LidarConfig& lidar,
                                 double lidar_forward_m, bool health_gates_lane)
    : lane_(std::move(lane)),
      min_range_m_(lidar.min_range_m),
      max_range_m_(lidar.max_range_m),
      lidar_forward_m_(lidar_forward_m),
      health_gates_lane_(health_gates_lane) {}

cv::Mat TruckPerception::PixelsRead() const {
  const cv::Mat& lane = lane_.view().footprint();
  cv::Mat read = health_.PixelsRead(lane.size());
  read |= lane;
  return read;
}

std::optional<truck::LaneEstimate> TruckPerception::OnFrame(const cv::Mat& frame, double t_s,
                                                            TimePoint stamp, double speed_mps) {
  if (!health_.Update(frame, t_s, speed_mps).healthy && health_gates_lane_) {
    return std::nullopt;  // a frozen, black or washed-out frame says nothing about the lane
  }
  std::optional<perception::Occluder> occluder;
  const perception::TrailerTrack& t = lidar_.target();
  if (t.valid) {
    occluder = perception::Occluder{lidar_forward_m_ + t.gap_m, t.lateral_m,
                                    t.width_m > 0.05 ? t.width_m : 0.174};
  }
  const perception::LaneDetection& d = lane_.Process(frame, t_s, occluder);
  if (!d.valid) {
    return std::nullopt;
  }
  truck::LaneEstimate lane;
  lane.preview_error_m = d.preview_error_m;
  lane.heading_error_rad = d.heading_error_rad;
  lane.curvature_per_m = d.curvature_per_m;
  lane.confidence = d.confidence;
  lane.stamp = stamp;
  return lane;
}

std::optional<truck::TrailerEstimate> TruckPerception::OnScan(const LidarScan& scan,
                                                              TimePoint stamp) {
  const perception::ScanView view{scan.start_time_s, 0.0,          scan.angle_step_rad,
                                  scan.ranges_m,     min_range_m_, max_range_m_};
  // The lane's curvature bends the tracker's lane gate round the curve.
  const double curvature = lane_.last().valid ? lane_.last().curvature_per_m : 0.0;
  const Result<perception::TrailerTrack> track = lidar_.Update(view, curvature);
  if (!track.ok() || !track->valid || track->state != perception::TargetState::kTracking) {
    return std::nullopt;  // measured in this scan, or not published
  }
  truck::TrailerEstimate est;
  est.gap_m = track->gap_m;
  est.lateral_m = track->lateral_m;
  est.closing_mps = track->closing_mps;
  est.confidence = track->confidence;
  est.stamp = stamp;
  return est;
}

}  // namespace cyclops::sim
