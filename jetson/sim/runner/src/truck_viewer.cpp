#include "truck_viewer.hpp"

#include <opencv2/imgproc.hpp>
#include <vector>

#include "cyclops/comms/viewer/foxglove_messages.hpp"
#include "cyclops/comms/viewer/platoon_channels.hpp"

namespace cyclops::sim {

namespace viewer = comms::viewer;

TruckViewer::TruckViewer(ViewerWriter& writer, viewer::ChannelId events, TruckViewerSetup setup)
    : writer_(writer),
      events_(events),
      setup_(std::move(setup)),
      frame_(viewer::TruckFrame(setup_.name)) {
  state_ = writer_.AddChannel(viewer::TruckStateChannel(viewer::TruckTopic(setup_.name, "state")));
  lidar_ = writer_.AddChannel(viewer::LaserScanChannel(viewer::TruckTopic(setup_.name, "lidar")));
  if (setup_.camera && setup_.camera_hz > 0.0) {
    camera_ = writer_.AddChannel(
        viewer::CompressedImageChannel(viewer::TruckTopic(setup_.name, "camera")));
    if (setup_.lane_picture) {
      lane_picture_ = writer_.AddChannel(
          viewer::CompressedImageChannel(viewer::TruckTopic(setup_.name, "camera/lane")));
    }
  }
}

void TruckViewer::OnState(std::int64_t log_time_ns, const PlatoonState& state) {
  const std::optional<Mode> previous = mode_;
  mode_ = state.mode;
  writer_.Deferred(state_, log_time_ns, [state, name = setup_.name, log_time_ns] {
    return viewer::EncodeTruckState(state, name, log_time_ns);
  });
  if (previous && *previous == state.mode) {
    return;
  }
  viewer::PlatoonEventRecord e;
  e.truck = setup_.name;
  e.truck_id = state.truck_id;
  e.mode = state.mode;
  e.previous_mode = previous.value_or(state.mode);
  e.faults = state.faults;
  e.cause = state.cause;
  e.text = ModeChangeText(setup_.name, e.previous_mode, e.mode, e.cause);
  writer_.Deferred(events_, log_time_ns,
                   [e, log_time_ns] { return viewer::EncodePlatoonEvent(e, log_time_ns); });
}

void TruckViewer::OnScan(std::int64_t log_time_ns, double angle_min_rad, double angle_step_rad,
                         std::span<const float> ranges_m) {
  writer_.Deferred(
      lidar_, log_time_ns,
      [ranges = std::vector<float>(ranges_m.begin(), ranges_m.end()), log_time_ns, frame = frame_,
       forward_m = setup_.lidar_forward_m, angle_min_rad, angle_step_rad] {
        return viewer::EncodeLaserScan(log_time_ns, frame, {forward_m, 0.0, 0.0}, angle_min_rad,
                                       angle_step_rad, ranges);
      });
}

bool TruckViewer::WantsFrame(double t_s) const {
  return camera_ != 0 && t_s >= next_frame_s_;
}

void TruckViewer::OnFrame(double t_s, std::int64_t log_time_ns, const cv::Mat& frame,
                          std::optional<perception::LaneOverlayInput> lane_picture,
                          const perception::BirdsEyeView* view) {
  // On a grid of the rate's periods, so that frames taken at the control cycles' instants
  // average the rate asked for; a frame long overdue restarts the grid.
  const double period_s = 1.0 / setup_.camera_hz;
  next_frame_s_ += period_s;
  if (next_frame_s_ <= t_s) {
    next_frame_s_ = t_s + period_s;
  }
  // A copy: the renderer draws the next frame into the same pixels.
  writer_.Image(camera_, log_time_ns, frame.clone(), frame_ + "/camera");
  if (lane_picture && view != nullptr && lane_picture_ != 0) {
    if (!view_) {
      view_ = std::make_shared<const perception::BirdsEyeView>(*view);
    }
    writer_.Picture(
        lane_picture_, log_time_ns,
        [view = view_,
         input = std::make_shared<const perception::LaneOverlayInput>(std::move(*lane_picture)),
         scale = setup_.lane_picture_scale] {
          cv::Mat picture = perception::DrawLaneOverlay(*view, *input);
          if (scale < 1.0) {
            cv::resize(picture, picture, cv::Size(), scale, scale, cv::INTER_AREA);
          }
          return picture;
        },
        frame_ + "/camera");
  }
}

}  // namespace cyclops::sim
