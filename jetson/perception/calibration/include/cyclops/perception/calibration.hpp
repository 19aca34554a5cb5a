#pragma once

// Intrinsic calibration of the front camera from views of a chessboard (Zhang's method), with
// either lens model of cyclops::CameraIntrinsics. Pure computation: the caller reads the images
// and writes the result (see cyclops/common/camera_config.hpp for the file format).
//
//   Result<CalibrationResult> r = CalibrateChessboard(images, {.cols = 9, .rows = 6,
//                                                     .square_m = 0.025}, LensModel::kBrown);

#include <opencv2/core.hpp>
#include <span>
#include <vector>

#include "cyclops/common/camera_model.hpp"
#include "cyclops/common/status.hpp"

namespace cyclops::perception {

// The board's inner corners (where four squares meet), not its squares.
struct ChessboardSpec {
  int cols = 9;
  int rows = 6;
  // Only scales the extrinsics: the intrinsics do not depend on it.
  double square_m = 0.025;
};

struct CalibrationOptions {
  // Zhang's method needs 3 views for the pinhole part alone; the distortion terms need views
  // that cover the field, so fewer than this is refused rather than returned as a poor fit.
  int min_views = 5;
  // Detection runs on a copy shrunk to at most this width (0: full size) and the corners are
  // then refined at full resolution: about twice as fast on large frames, at some cost in
  // accuracy (Udacity set: RMS 0.95 instead of 0.89 px at 640 of 1280 px).
  int detect_max_width_px = 0;
  // cornerSubPix half window; OpenCV's usual 11 x 11 suits squares of 20 px and more.
  int subpix_half_window_px = 5;
  // Views may differ from the first image's size by this much in width and height (their
  // corners are used as measured): re-saved photos are sometimes a pixel larger, as two of the
  // Udacity views are (1281 x 721 among 1280 x 720), which moves no corner measurably.
  int size_tolerance_px = 2;
  // Kannala-Brandt only: ask cv::fisheye::calibrate to drop ill-conditioned views; if it then
  // fails, calibrate again without the check.
  bool fisheye_check_cond = true;
};

struct ViewResult {
  bool found = false;
  // Reprojection RMS over this view's corners; 0 when the board was not found.
  double rms_px = 0.0;
  // Refined inner corners, row by row (empty when not found).
  std::vector<cv::Point2f> corners_px;
};

struct CalibrationResult {
  CameraIntrinsics intrinsics;
  // Over every corner of every view used: sqrt(mean squared reprojection distance).
  double rms_px = 0.0;
  // One per input image, in input order.
  std::vector<ViewResult> views;
  int views_used = 0;
};

// Finds the board's inner corners in one image (gray, BGR or BGRA, 8-bit); empty if the board
// is not completely visible.
std::vector<cv::Point2f> FindChessboard(const cv::Mat& image, const ChessboardSpec& board,
                                        const CalibrationOptions& options = {});

// The calibration's image size is the first image's; see size_tolerance_px. kInvalidArgument for
// bad input (sizes, board, empty list), kFailedPrecondition when fewer than options.min_views
// boards are found, kInternal when the solver fails.
Result<CalibrationResult> CalibrateChessboard(std::span<const cv::Mat> images,
                                              const ChessboardSpec& board, LensModel model,
                                              const CalibrationOptions& options = {});

// OpenCV's camera matrix and distortion vector for the intrinsics: Brown as (k1, k2, p1, p2,
// k3), Kannala-Brandt as (k1, k2, k3, k4).
cv::Matx33d CameraMatrix(const CameraIntrinsics& intrinsics);
cv::Mat DistortionCoefficients(const CameraIntrinsics& intrinsics);

// The image as a pinhole camera with the same focal lengths and principal point would see it
// (output pixels whose source lies off the image come out black).
cv::Mat Undistort(const cv::Mat& image, const CameraIntrinsics& intrinsics);

}  // namespace cyclops::perception
