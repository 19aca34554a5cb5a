#pragma once

// The bird's-eye view of the floor ahead of the truck: one precomputed fixed-point remap takes
// the camera's raw (distorted) grey frame straight to a metric top view, folding the lens
// model's undistortion and the perspective warp into a single interpolation.
//
// Vehicle frame: origin on the floor under the reference point the truck's controllers use
// (the tractor's rear-axle centre), x forward, y left, z up, metres. The view covers
// x in [near_m, far_m] and y in [-half_width_m, half_width_m]; row 0 is the far edge, column 0
// the left edge. Rows and columns have their own scale (a highway view is long and narrow).
//
// Two ways to tie the view to the camera, both from the calibration file:
// - kMount: the camera's pose on the truck (height, pitch, yaw, roll) and its intrinsics;
//   exact for a flat floor, and what the simulator's trucks use.
// - kHomography: a trapezoid picked in the undistorted image (the usual "src/dst" warp) and
//   the metric size of the rectangle it maps to: for a camera whose pose is not measured.

#include <Eigen/Core>
#include <array>
#include <opencv2/core/mat.hpp>
#include <optional>

#include "cyclops/common/camera_model.hpp"
#include "cyclops/common/config.hpp"
#include "cyclops/common/cpu_features.hpp"
#include "cyclops/common/status.hpp"
#include "cyclops/perception/bilinear_remap.hpp"

namespace cyclops::perception {

// Where the camera sits: metres from the vehicle frame's origin, and its attitude. A level
// camera looks along x; pitch tips it down, yaw turns it left, roll turns it about its axis.
struct CameraPose {
  double forward_m = 0.34;
  double left_m = 0.0;
  double height_m = 0.26;
  double pitch_down_rad = 0.0;
  double yaw_rad = 0.0;
  double roll_rad = 0.0;

  // Camera frame (OpenCV: x right, y down, z optical axis) to vehicle frame.
  Eigen::Matrix3d VehicleFromCamera() const;
};

// A perspective warp picked by hand: four points of the undistorted image (pixels, in the
// intrinsics' pinhole camera) and the floor points they show (vehicle frame, metres).
struct HomographyWarp {
  std::array<cv::Point2d, 4> image_px;
  std::array<cv::Point2d, 4> floor_m;  // (x forward, y left)
};

struct BirdsEyeCalibration {
  enum class Kind { kMount, kHomography };
  Kind kind = Kind::kMount;
  CameraIntrinsics intrinsics = CameraIntrinsics::WideLens();
  CameraPose pose;                     // kMount
  std::optional<HomographyWarp> warp;  // kHomography
  double near_m = 0.45;
  double far_m = 1.54;
  double half_width_m = 0.385;
  double px_per_m_forward = 250.0;  // rows
  double px_per_m_lateral = 250.0;  // columns

  int width_px() const;
  int height_px() const;
  Status Validate() const;
};

// Reads `camera` (intrinsics), `mount` or `homography`, and `view` from a calibration file's
// root, refusing unknown keys. Angles in the file are in degrees (`*_deg`).
Result<BirdsEyeCalibration> ParseBirdsEyeCalibration(const ConfigNode& root);

class BirdsEyeView {
 public:
  static Result<BirdsEyeView> Create(const BirdsEyeCalibration& calibration);

  const BirdsEyeCalibration& calibration() const { return calibration_; }
  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }

  // `frame` is the camera's grey frame at the intrinsics' size (CV_8UC1); `view` is
  // reallocated if needed. Pixels the camera cannot see are 0, and `valid()` says which.
  void Warp(const cv::Mat& frame, cv::Mat& view) const;
  // The widest vectors Warp may use where the CPU has them (the default: the widest it has),
  // or none: then it is cv::remap's. For benchmarks of the portable path.
  void AllowVectors(VectorWidth widest) { remap_.AllowVectors(widest); }
  // 255 where the view sees the floor through the lens's valid field, 0 elsewhere.
  const cv::Mat& valid() const { return valid_; }
  // 255 at the frame's pixels that Warp reads (each view pixel's four interpolation
  // neighbours), 0 elsewhere: a renderer that draws only what is read must draw these.
  const cv::Mat& footprint() const { return footprint_; }

  // The floor point at the centre of view pixel (column u, row v), and back.
  double ForwardOfRow(double v) const { return far_m_ - (v + 0.5) / row_px_per_m_; }
  double LeftOfColumn(double u) const { return half_width_m_ - (u + 0.5) / column_px_per_m_; }
  double RowOfForward(double x_m) const { return (far_m_ - x_m) * row_px_per_m_ - 0.5; }
  double ColumnOfLeft(double y_m) const { return (half_width_m_ - y_m) * column_px_per_m_ - 0.5; }
  double row_px_per_m() const { return row_px_per_m_; }
  double column_px_per_m() const { return column_px_per_m_; }

  // Where a floor point (vehicle frame) images in the raw frame; nothing if it is not seen.
  std::optional<cv::Point2d> FloorToImage(double x_m, double y_m) const;

 private:
  explicit BirdsEyeView(const BirdsEyeCalibration& calibration);
  Status Build();

  BirdsEyeCalibration calibration_;
  CameraModel model_;
  int width_px_ = 0;
  int height_px_ = 0;
  double far_m_ = 0.0;
  double half_width_m_ = 0.0;
  double row_px_per_m_ = 0.0;
  double column_px_per_m_ = 0.0;
  Eigen::Matrix3d camera_from_vehicle_ = Eigen::Matrix3d::Identity();
  // kHomography: undistorted image pixel from view pixel.
  Eigen::Matrix3d image_from_view_ = Eigen::Matrix3d::Identity();
  cv::Mat map_xy_;       // CV_16SC2: integer source pixel
  cv::Mat map_frac_;     // CV_16UC1: its interpolation table index
  BilinearRemap remap_;  // the same maps, for grey frames
  cv::Mat valid_;
  cv::Mat footprint_;
};

}  // namespace cyclops::perception
