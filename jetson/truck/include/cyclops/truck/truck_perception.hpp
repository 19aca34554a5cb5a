#pragma once

// One truck's perception as cyclops-truck runs it, on a real truck or in the simulator: camera
// health and the lane detector on each frame (with the dynamic ROI cut from the lidar track),
// the lidar tracker on each completed scan. It turns their outputs into the truck stack's
// estimates and publishes only what was measured: a rejected frame, an unhealthy camera or a
// scan without the trailer yields nothing, so the stack's own timeouts see the loss.

#include <opencv2/core/mat.hpp>
#include <optional>
#include <span>

#include "cyclops/interfaces/messages.hpp"
#include "cyclops/interfaces/truck_geometry.hpp"
#include "cyclops/perception/baseline_lane_detector.hpp"
#include "cyclops/perception/birds_eye.hpp"
#include "cyclops/perception/camera_health.hpp"
#include "cyclops/perception/lane_detector.hpp"
#include "cyclops/perception/lane_overlay.hpp"
#include "cyclops/perception/lidar_tracker.hpp"
#include "cyclops/perception/swept_path.hpp"

namespace cyclops::truck {

struct TruckPerceptionConfig {
  perception::BirdsEyeCalibration camera;  // the lens and its pose on the cab
  perception::LaneDetectorParams lane;     // its preview point and ROI mode among them
  perception::LidarTrackerParams lidar;
  perception::CameraHealthParams camera_health;
  TruckGeometry geometry;  // the lidar's mount, the trailer's width, the swept path's
  double lidar_min_range_m = 0.2;
  double lidar_max_range_m = 25.0;
  // Camera health gates the lane detector: a frozen or blind camera yields no lane. Off, the
  // detector reads whatever frame it gets, as the original trucks did.
  bool health_gates_lane = true;
  // The original implementation's lane detector instead of ours (for the paper's comparisons):
  // its row cut when lane.roi_mode is kRows, its static ROI otherwise.
  bool original_detector = false;
  // The leader: what is ahead is the nearest obstacle in the path it is about to sweep, for its
  // emergency braking, rather than a tracked trailer in the lane gate.
  std::optional<perception::SweptPathParams> obstacle_path;
};

// Its own scalars, the section `truck_perception` (docs/params.md lists them).
const ParamTable<TruckPerceptionConfig>& TruckPerceptionParamTable();

class TruckPerception {
 public:
  static Result<TruckPerception> Create(const TruckPerceptionConfig& config);

  // One time for each measurement, its stamp: the instant the frame was captured or the
  // revolution completed. The filters run on it, and the estimates carry it.
  std::optional<LaneEstimate> OnFrame(const cv::Mat& frame, TimePoint stamp, double speed_mps);
  // One revolution: beam i at angle_min + i * increment (sensor frame);
  // `path_curvature_per_m` is what the truck drives (its lane's, or its steering's), which
  // the leader's swept path follows, and a follower's lane gate when it has no lane.
  std::optional<TrailerEstimate> OnScan(double angle_min_rad, double angle_increment_rad,
                                        std::span<const float> ranges_m, TimePoint stamp,
                                        double path_curvature_per_m = 0.0);

  // The frame's pixels that camera health and the lane detector read.
  cv::Mat PixelsRead() const;

  // What camera health says of the latest frame, for the truck stack.
  CameraReport Camera(TimePoint stamp) const;
  const perception::LaneDetection& lane() const {
    return lane_ ? lane_->last() : baseline_->last();
  }
  // What our detector's last search masked (nullptr with the original detector): where the
  // trailer the lidar tracks cut the view.
  const perception::LaneDebug* lane_debug() const { return lane_ ? &lane_->debug() : nullptr; }
  const perception::TrailerTrack& trailer() const { return lidar_.target(); }
  // The lane detector's picture of its last frame (perception/lane_overlay.hpp), `frame` being
  // that frame; none with the original detector, which keeps no search to draw. Or what it is
  // drawn from, copied out, and the view to draw it with, for drawing elsewhere.
  std::optional<cv::Mat> LaneOverlay(const cv::Mat& frame) const;
  std::optional<perception::LaneOverlayInput> CaptureLaneOverlay(const cv::Mat& frame) const;
  const perception::BirdsEyeView* lane_view() const { return lane_ ? &lane_->view() : nullptr; }
  // Scans the tracker refused as malformed (counted, never silently used).
  std::uint64_t scans_rejected() const { return lidar_.counters().scans_rejected; }
  const perception::CameraHealthStatus& health() const { return health_.status(); }

 private:
  explicit TruckPerception(const TruckPerceptionConfig& config);

  // One of the two.
  std::optional<perception::LaneDetector> lane_;
  std::optional<perception::BaselineLaneDetector> baseline_;
  perception::LidarTracker lidar_;
  perception::CameraHealth health_;
  double min_range_m_;
  double max_range_m_;
  TruckGeometry geometry_;
  double preview_m_;
  bool health_gates_lane_;
  std::optional<perception::SweptPathParams> obstacle_path_;
};

}  // namespace cyclops::truck
