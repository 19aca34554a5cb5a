#pragma once

// One truck's own channels for the viewers (docs/viewers.md): its state, its mode changes on
// the platoon's event channel, its lidar scans and its camera with the lane detector's
// picture. The lock-step run and the replay of a truck's recording show a truck alike.

#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <span>
#include <string>

#include "cyclops/interfaces/messages.hpp"
#include "cyclops/perception/birds_eye.hpp"
#include "cyclops/perception/lane_overlay.hpp"
#include "viewer_writer.hpp"

namespace cyclops::sim {

struct TruckViewerSetup {
  std::string name;
  double lidar_forward_m = 0.0;  // where its scans start, ahead of the rear axle
  bool camera = false;
  bool lane_picture = false;
  double camera_hz = 0.0;
  double lane_picture_scale = 1.0;
};

class TruckViewer {
 public:
  TruckViewer(ViewerWriter& writer, comms::viewer::ChannelId events, TruckViewerSetup setup);

  // Its state, and an event when its mode changed (or on its first state, where it starts).
  void OnState(std::int64_t log_time_ns, const PlatoonState& state);
  void OnScan(std::int64_t log_time_ns, double angle_min_rad, double angle_step_rad,
              std::span<const float> ranges_m);
  // Whether a frame at `t_s` is due (camera_hz), and the frame with what the detector's
  // picture of it is drawn from (drawn on the writer's worker, with `view`, which this copies
  // once: a truck's view never changes).
  bool WantsFrame(double t_s) const;
  void OnFrame(double t_s, std::int64_t log_time_ns, const cv::Mat& frame,
               std::optional<perception::LaneOverlayInput> lane_picture,
               const perception::BirdsEyeView* view);
  // The mode its last state gave; none before its first (or for a crashed program).
  const std::optional<Mode>& mode() const { return mode_; }
  void Forget() { mode_.reset(); }

 private:
  ViewerWriter& writer_;
  comms::viewer::ChannelId events_;
  TruckViewerSetup setup_;
  std::string frame_;
  comms::viewer::ChannelId state_ = 0;
  comms::viewer::ChannelId lidar_ = 0;
  comms::viewer::ChannelId camera_ = 0;
  comms::viewer::ChannelId lane_picture_ = 0;
  std::optional<Mode> mode_;
  double next_frame_s_ = 0.0;
  std::shared_ptr<const perception::BirdsEyeView> view_;
};

}  // namespace cyclops::sim
