#pragma once

// A debug picture of the lane detector's last frame: on the left the camera frame with the
// bird's-eye area's outline and the fitted lines projected back into it; on the right the
// bird's-eye view with the paint found (white), the ROI cut or trailer wedge (red), the search
// windows (green), the samples and the fits (left blue, right yellow, centre magenta).

#include <opencv2/core/mat.hpp>

#include "cyclops/perception/lane_detector.hpp"

namespace cyclops::perception {

// `frame` is the frame the detector last processed (grey or BGR). Returns a BGR image.
cv::Mat DrawLaneOverlay(const LaneDetector& detector, const cv::Mat& frame);

// The same in two steps, so that the drawing can wait or run on another thread while the
// detector goes on: what the picture shows, copied out of the detector (the frame and its
// debug images deep), then the picture drawn with the detector's view (or a copy of it: the
// view never changes).
struct LaneOverlayInput {
  cv::Mat frame;
  LaneDebug debug;
  LaneDetection detection;
};
LaneOverlayInput CaptureLaneOverlay(const LaneDetector& detector, const cv::Mat& frame);
cv::Mat DrawLaneOverlay(const BirdsEyeView& view, const LaneOverlayInput& input);

}  // namespace cyclops::perception
