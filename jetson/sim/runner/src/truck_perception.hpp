#pragma once

// One simulated truck's perception, as cyclops-truck runs it: camera health and the lane
// detector on each rendered frame (with the dynamic ROI cut from the lidar track), the lidar
// tracker on each completed scan. It turns their outputs into the truck stack's estimates and
// publishes only what was measured: a rejected frame, an unhealthy camera or a scan without
// the trailer yields nothing, so the stack's own timeouts see the loss.

#include <opencv2/core/mat.hpp>
#include <optional>

#include "cyclops/perception/camera_health.hpp"
#include "cyclops/perception/lane_detector.hpp"
#include "cyclops/perception/lidar_tracker.hpp"
#include "cyclops/sim/camera_renderer.hpp"
#include "cyclops/sim/lidar.hpp"
#include "cyclops/truck/messages.hpp"

namespace cyclops::sim {

class TruckPerception {
 public:
  // `camera`: the simulated camera (a perfectly calibrated one: the detector's calibration is
  // the renderer's); `lidar_forward_m`: the lidar ahead of the rear axle; `preview_m`: the
  // preview point ahead of the rear axle.
  static Result<TruckPerception> Create(const CameraConfig& camera, const LidarConfig& lidar,
                                        double lidar_forward_m, double preview_m,
                                        perception::RoiMode roi, bool health_gates_lane);

  std::optional<truck::LaneEstimate> OnFrame(const cv::Mat& frame, double t_s, TimePoint stamp,
                                             double speed_mps);
  std::optional<truck::TrailerEstimate> OnScan(const LidarScan& scan, TimePoint stamp);

  // The frame's pixels that camera health and the lane detector read.
  cv::Mat PixelsRead() const;

  const perception::LaneDetection& lane() const { return lane_.last(); }
  const perception::TrailerTrack& trailer() const { return lidar_.target(); }
  // Scans the tracker refused as malformed (counted, never silently used).
  std::uint64_t scans_rejected() const { return lidar_.counters().scans_rejected; }
  const perception::CameraHealthStatus& health() const { return health_.status(); }

 private:
  TruckPerception(perception::LaneDetector lane, const LidarConfig& lidar, double lidar_forward_m,
                  bool health_gates_lane);

  perception::LaneDetector lane_;
  perception::LidarTracker lidar_;
  perception::CameraHealth health_;
  double min_range_m_;
  double max_range_m_;
  double lidar_forward_m_;
  bool health_gates_lane_;
};

}  // namespace cyclops::sim
