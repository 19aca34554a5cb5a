#include "cyclops/truck/truck_perception.hpp"

#include "cyclops/perception/lane_overlay.hpp"

namespace cyclops::truck {
namespace {

// The tracker works in the rear-axle frame, from where the geometry mounts the lidar: its lane
// gate's arc starts at the axle the truck turns about, and its gaps are still the lidar's.
perception::LidarTrackerParams Mounted(perception::LidarTrackerParams params,
                                       const TruckGeometry& geometry) {
  params.mount_offset = Vec2{geometry.lidar_forward_m, 0.0};
  return params;
}

}  // namespace

Result<TruckPerception> TruckPerception::Create(const TruckPerceptionConfig& config) {
  Result<perception::BirdsEyeView> view = perception::BirdsEyeView::Create(config.camera);
  if (!view.ok()) {
    return view.status();
  }
  if (Status s = config.lane.Validate(); !s.ok()) {
    return s;
  }
  TruckPerception p(config);
  if (config.original_detector) {
    p.baseline_.emplace(std::move(view).value(), config.lane.preview_m,
                        config.lane.roi_mode == perception::RoiMode::kRows,
                        config.geometry.lidar_forward_m);
  } else {
    p.lane_.emplace(std::move(view).value(), config.lane);
  }
  return p;
}

TruckPerception::TruckPerception(const TruckPerceptionConfig& config)
    : lidar_(Mounted(config.lidar, config.geometry)),
      health_(config.camera_health),
      min_range_m_(config.lidar_min_range_m),
      max_range_m_(config.lidar_max_range_m),
      geometry_(config.geometry),
      preview_m_(config.lane.preview_m),
      health_gates_lane_(config.health_gates_lane),
      obstacle_path_(config.obstacle_path) {}

CameraReport TruckPerception::Camera(TimePoint stamp) const {
  // Unchecked (the original trucks), every frame is taken for a good one.
  return {stamp, health_.status().healthy || !health_gates_lane_};
}

std::optional<cv::Mat> TruckPerception::LaneOverlay(const cv::Mat& frame) const {
  if (!lane_) {
    return std::nullopt;
  }
  return perception::DrawLaneOverlay(*lane_, frame);
}

std::optional<perception::LaneOverlayInput> TruckPerception::CaptureLaneOverlay(
    const cv::Mat& frame) const {
  if (!lane_) {
    return std::nullopt;
  }
  return perception::CaptureLaneOverlay(*lane_, frame);
}

cv::Mat TruckPerception::PixelsRead() const {
  const cv::Mat& lane = lane_ ? lane_->view().footprint() : baseline_->view().footprint();
  cv::Mat read = health_.PixelsRead(lane.size());
  read |= lane;
  return read;
}

std::optional<LaneEstimate> TruckPerception::OnFrame(const cv::Mat& frame, TimePoint stamp,
                                                     double speed_mps) {
  const double t_s = ToSeconds(stamp);
  if (!health_.Update(frame, t_s, speed_mps).healthy && health_gates_lane_) {
    return std::nullopt;  // a frozen, black or washed-out frame says nothing about the lane
  }
  std::optional<perception::Occluder> occluder;
  const perception::TrailerTrack& t = lidar_.target();
  if (t.valid) {
    // A face seen too narrow to measure (grazing, partly hidden) is the trailer's own width.
    occluder = perception::Occluder{geometry_.lidar_forward_m + t.gap_m, t.lateral_m,
                                    t.width_m > 0.05 ? t.width_m : geometry_.trailer_width_m};
  }
  const perception::LaneDetection& d =
      lane_ ? lane_->Process(frame, t_s, occluder) : baseline_->Process(frame, t_s, occluder);
  if (!d.valid) {
    return std::nullopt;
  }
  LaneEstimate lane;
  lane.preview_m = preview_m_;
  lane.preview_error_m = d.preview_error_m;
  lane.heading_error_rad = d.heading_error_rad;
  lane.curvature_per_m = d.curvature_per_m;
  lane.confidence = d.confidence;
  lane.stamp = stamp;
  return lane;
}

std::optional<TrailerEstimate> TruckPerception::OnScan(double angle_min_rad,
                                                       double angle_increment_rad,
                                                       std::span<const float> ranges_m,
                                                       TimePoint stamp,
                                                       double path_curvature_per_m) {
  const double t_s = ToSeconds(stamp);
  const perception::ScanView view{t_s,      angle_min_rad, angle_increment_rad,
                                  ranges_m, min_range_m_,  max_range_m_};
  // The lane's curvature bends the tracker's lane gate round the curve; without a lane (a
  // follower on its trailer alone), the curvature it steers: in a bend a straight gate loses
  // a trailer 1.5 m ahead, which sits 0.3 m to the side of it.
  const double curvature = lane().valid ? lane().curvature_per_m : path_curvature_per_m;
  const Result<perception::TrailerTrack> track = lidar_.Update(view, curvature);
  if (obstacle_path_) {
    if (!track.ok()) {
      return std::nullopt;  // a malformed scan: counted by the tracker, nothing seen
    }
    const std::optional<perception::PathObstacle> obstacle = perception::NearestInSweptPath(
        lidar_.points(), path_curvature_per_m, geometry_, *obstacle_path_);
    if (!obstacle) {
      return std::nullopt;
    }
    TrailerEstimate est;
    est.gap_m = obstacle->distance_m;
    est.lateral_m = obstacle->offset_m;
    est.stamp = stamp;
    return est;
  }
  if (!track.ok() || !track->valid || track->state != perception::TargetState::kTracking) {
    return std::nullopt;  // measured in this scan, or not published
  }
  TrailerEstimate est;
  est.gap_m = track->gap_m;
  est.lateral_m = track->lateral_m;
  est.confidence = track->confidence;
  est.stamp = stamp;
  return est;
}

}  // namespace cyclops::truck

namespace cyclops::truck {
namespace {

using P = TruckPerceptionConfig;

std::optional<ParamError> Relations(const P& p) {
  if (!(p.lidar_min_range_m < p.lidar_max_range_m)) {
    return ParamError{"lidar_max_range_m", "must be above lidar_min_range_m"};
  }
  return std::nullopt;
}

// The lidar's place is the truck's geometry, not a row.
const ParamSpec<P> kRows[] = {
    {"lidar_min_range_m", [](P& p) -> double& { return p.lidar_min_range_m; }, "m", 0.0, 100.0,
     "nearer lidar returns are dropped"},
    {"lidar_max_range_m", [](P& p) -> double& { return p.lidar_max_range_m; }, "m", 0.0, 100.0,
     "farther lidar returns are dropped", 1.0, ParamBounds::kOpenMin},
    {"health_gates_lane", [](P& p) -> bool& { return p.health_gates_lane; }, "", 0.0, 0.0,
     "an unhealthy camera yields no lane"},
    {"original_detector", [](P& p) -> bool& { return p.original_detector; }, "", 0.0, 0.0,
     "the original implementation's lane detector instead of ours"},
};

const ParamTable<P> kTable{"truck_perception", kRows, Relations};

}  // namespace

const ParamTable<TruckPerceptionConfig>& TruckPerceptionParamTable() {
  return kTable;
}

}  // namespace cyclops::truck
