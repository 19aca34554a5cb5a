#pragma once

// The original Cyclops lane detector's algorithm, re-implemented from its description
// (shared/reference/original-implementation.md §2.2-2.8) for comparison experiments: the
// paper's follower at a 0.6 m gap leaves its lane behind a white trailer with the static ROI,
// and the simulator must be able to show that with the original's own algorithm, not ours.
//
// What it does, as the original did: 5x5 Gaussian blur, grey, global threshold 128; a column
// histogram over the near half of the warped image; left and right peaks either side of the
// truck's axis (no peak: every old coefficient stays); 9 sliding windows per line with a fixed
// margin and min_pix, moving by the last shift ("momentum") across an empty window; one sample
// per row (the mean column of that row's pixels in the window); unweighted 2nd-order fits. No
// lane-width, curvature or temporal check, no confidence and no lost state: once a fit exists
// the lane is always valid. Its dynamic ROI cuts the rows beyond the trailer's face from the
// windows, but not from the histogram, and only for gaps of 0.30-1.24 m.
//
// It runs in our metric bird's-eye view, over the floor the original's 640x480 warped image
// covered (0.26-1.24 m ahead of the lidar, 0.385 m either side), with its pixel constants turned
// into metres (see the .cpp); its outputs are in the vehicle frame like LaneDetector's.

#include <opencv2/core/mat.hpp>
#include <optional>
#include <vector>

#include "cyclops/perception/birds_eye.hpp"
#include "cyclops/perception/lane_detector.hpp"

namespace cyclops::perception {

class BaselineLaneDetector {
 public:
  // `preview_m`: where the outputs are taken, ahead of the origin (the original's preview row
  // is 1.34 m ahead of it). `row_cut_roi`: the original's dynamic ROI; false is its static ROI.
  // `lidar_forward_m`: the lidar ahead of the origin, which the original's rows are placed from.
  BaselineLaneDetector(BirdsEyeView view, double preview_m, bool row_cut_roi,
                       double lidar_forward_m);

  const BirdsEyeView& view() const { return view_; }

  // One camera frame (grey or BGR, at the calibration's size) taken at `stamp_s`, with the
  // preceding trailer if the lidar sees one (used only with `row_cut_roi`).
  const LaneDetection& Process(const cv::Mat& frame, double stamp_s,
                               const std::optional<Occluder>& occluder);
  const LaneDetection& last() const { return detection_; }

  // The last frame's thresholded view (0/1), for overlays.
  const cv::Mat& binary() const { return binary_; }

 private:
  struct Sample {
    double x_m;
    double y_m;
  };
  struct Rows {
    int begin;
    int end;
  };
  void Binarise(const cv::Mat& frame);
  // The view's rows whose floor lies in [near_m, far_m).
  Rows RowsBetween(double near_m, double far_m) const;
  std::optional<int> FindBase(bool left, double near_m);
  void SlidingWindows(int base_column, double near_m, double far_m, std::vector<Sample>& samples);
  static LaneLine Fit(const std::vector<Sample>& samples);
  void Evaluate();

  BirdsEyeView view_;
  double preview_m_;
  double lidar_forward_m_;
  bool row_cut_roi_;
  int column_begin_ = 0;  // the columns the original's image covered
  int column_end_ = 0;
  double margin_px_ = 1.0;
  double min_pixels_ = 0.0;  // a window needs more than this many white pixels
  cv::Mat grey_;
  cv::Mat blurred_;
  cv::Mat binary_;
  cv::Mat histogram_;
  std::vector<Sample> left_samples_;
  std::vector<Sample> right_samples_;
  std::vector<Sample> window_;
  LaneDetection detection_;
  std::optional<double> last_fit_s_;
};

}  // namespace cyclops::perception
