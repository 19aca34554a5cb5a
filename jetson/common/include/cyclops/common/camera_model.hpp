#pragma once

// Lens models for the trucks' front camera, shared by the renderer, the lane detector and the
// calibration tools. The camera frame is OpenCV's: x right, y down, z along the optical axis;
// pixel coordinates have the centre of the top-left pixel at (0, 0).
//
// - Brown (OpenCV's default model; the original trucks' calibrations, k1..k3 and p1, p2): a
//   polynomial in the radius of the normalised pinhole point. With the trucks' strong negative
//   k1 it folds back beyond about 55 degrees off axis, so it is valid only inside a disk;
//   projection and back-projection refuse what lies outside it.
// - Kannala-Brandt (OpenCV's cv::fisheye): a polynomial in the angle off axis, valid to and
//   beyond 90 degrees; the model a wide lens is rendered with.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "cyclops/common/status.hpp"

namespace cyclops {

enum class LensModel { kBrown, kKannalaBrandt };

struct CameraIntrinsics {
  int width_px = 640;
  int height_px = 480;
  double fx_px = 329.108;
  double fy_px = 329.108;
  double cx_px = 320.0;
  double cy_px = 240.0;
  LensModel model = LensModel::kBrown;
  // Brown: k1, k2, k3 (the fourth unused). Kannala-Brandt: k1..k4.
  std::array<double, 4> k = {0.0, 0.0, 0.0, 0.0};
  // Brown's tangential terms.
  double p1 = 0.0;
  double p2 = 0.0;

  // The original trucks' calibrations (truck 0 LV, 1 FV1, 2 FV2; Brown, 640x480).
  static CameraIntrinsics OriginalTruck(int truck_id);
  // The ELP wide lens as Kannala-Brandt: fitted to the LV's Brown calibration up to 50 degrees
  // off axis (within 0.34 px) and monotonic beyond, so that the whole frame is covered.
  static CameraIntrinsics WideLens();
  // Checks sizes, focal lengths and the principal point.
  Status Validate() const;

  bool operator==(const CameraIntrinsics&) const = default;
};

class CameraModel {
 public:
  explicit CameraModel(const CameraIntrinsics& intrinsics);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

  // The pixel a camera-frame point images to; nothing for a point behind the lens or outside
  // the model's valid field.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& point_camera) const;
  // The unit ray (camera frame) that images to a pixel; nothing outside the valid field.
  std::optional<Eigen::Vector3d> Unproject(const Eigen::Vector2d& pixel) const;

  // The largest angle off axis the model is valid for (rad).
  double max_field_angle_rad() const { return max_theta_rad_; }

 private:
  // Normalised coordinates (x/z, y/z) to distorted normalised coordinates, for Brown.
  Eigen::Vector2d DistortBrown(const Eigen::Vector2d& undistorted) const;
  // theta -> theta_d for Kannala-Brandt.
  double DistortAngle(double theta_rad) const;

  CameraIntrinsics intrinsics_;
  double max_theta_rad_ = 0.0;
  // Brown: the largest undistorted radius that is still valid.
  double max_radius_ = 0.0;
};

}  // namespace cyclops
