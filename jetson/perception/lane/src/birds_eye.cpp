#include "cyclops/perception/birds_eye.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "cyclops/common/cpu_features.hpp"

namespace cyclops::perception {

Eigen::Matrix3d CameraPose::VehicleFromCamera() const {
  // A level camera looking along the vehicle's x: camera x is the vehicle's -y, camera y its
  // -z, the optical axis its x. Then pitch about the vehicle's y, yaw about its z, and roll
  // about the optical axis (the simulator's renderer composes its mount the same way).
  Eigen::Matrix3d level;
  level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).matrix() *
         Eigen::AngleAxisd(pitch_down_rad, Eigen::Vector3d::UnitY()).matrix() * level *
         Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()).matrix();
}

int BirdsEyeCalibration::width_px() const {
  return static_cast<int>(std::lround(2.0 * half_width_m * px_per_m_lateral));
}

int BirdsEyeCalibration::height_px() const {
  return static_cast<int>(std::lround((far_m - near_m) * px_per_m_forward));
}

Status BirdsEyeCalibration::Validate() const {
  if (Status s = intrinsics.Validate(); !s.ok()) {
    return s;
  }
  if (!(far_m > near_m)) {
    return {StatusCode::kInvalidArgument, "view: far_m must exceed near_m"};
  }
  if (!(half_width_m > 0.0) || !(px_per_m_forward > 0.0) || !(px_per_m_lateral > 0.0)) {
    return {StatusCode::kInvalidArgument, "view: half_width_m and the scales must be positive"};
  }
  const long pixels = static_cast<long>(width_px()) * height_px();
  if (width_px() < 16 || height_px() < 16 || pixels > 4'000'000) {
    return {StatusCode::kInvalidArgument,
            "view: " + std::to_string(width_px()) + "x" + std::to_string(height_px()) +
                " px is outside 16x16 .. 4 Mpx; check the extent and scales"};
  }
  if (kind == Kind::kMount && !(pose.height_m > 0.0)) {
    return {StatusCode::kInvalidArgument, "mount: height_m must be positive"};
  }
  if (kind == Kind::kHomography && !warp.has_value()) {
    return {StatusCode::kInvalidArgument, "homography: missing"};
  }
  return Status::Ok();
}

BirdsEyeView::BirdsEyeView(const BirdsEyeCalibration& calibration)
    : calibration_(calibration),
      model_(calibration.intrinsics),
      width_px_(calibration.width_px()),
      height_px_(calibration.height_px()),
      far_m_(calibration.far_m),
      half_width_m_(calibration.half_width_m),
      row_px_per_m_(calibration.px_per_m_forward),
      column_px_per_m_(calibration.px_per_m_lateral) {}

Result<BirdsEyeView> BirdsEyeView::Create(const BirdsEyeCalibration& calibration) {
  if (Status s = calibration.Validate(); !s.ok()) {
    return s;
  }
  BirdsEyeView view(calibration);
  if (Status s = view.Build(); !s.ok()) {
    return s;
  }
  return view;
}

std::optional<cv::Point2d> BirdsEyeView::FloorToImage(double x_m, double y_m) const {
  const CameraIntrinsics& in = calibration_.intrinsics;
  Eigen::Vector3d ray;
  if (calibration_.kind == BirdsEyeCalibration::Kind::kMount) {
    const CameraPose& p = calibration_.pose;
    ray = camera_from_vehicle_ * Eigen::Vector3d(x_m - p.forward_m, y_m - p.left_m, -p.height_m);
  } else {
    const Eigen::Vector3d q =
        image_from_view_ * Eigen::Vector3d(ColumnOfLeft(y_m), RowOfForward(x_m), 1.0);
    if (!(q.z() > 0.0)) {
      return std::nullopt;
    }
    ray = {(q.x() / q.z() - in.cx_px) / in.fx_px, (q.y() / q.z() - in.cy_px) / in.fy_px, 1.0};
  }
  const auto pixel = model_.Project(ray);
  if (!pixel || pixel->x() < 0.0 || pixel->y() < 0.0 || pixel->x() > in.width_px - 1.0 ||
      pixel->y() > in.height_px - 1.0) {
    return std::nullopt;
  }
  return cv::Point2d(pixel->x(), pixel->y());
}

Status BirdsEyeView::Build() {
  if (calibration_.kind == BirdsEyeCalibration::Kind::kMount) {
    camera_from_vehicle_ = calibration_.pose.VehicleFromCamera().transpose();
  } else {
    const HomographyWarp& w = *calibration_.warp;
    std::vector<cv::Point2f> view_px;
    std::vector<cv::Point2f> image_px;
    for (std::size_t i = 0; i < 4; ++i) {
      view_px.emplace_back(static_cast<float>(ColumnOfLeft(w.floor_m[i].y)),
                           static_cast<float>(RowOfForward(w.floor_m[i].x)));
      image_px.emplace_back(static_cast<float>(w.image_px[i].x),
                            static_cast<float>(w.image_px[i].y));
    }
    const cv::Mat h = cv::getPerspectiveTransform(view_px, image_px);
    if (h.empty() || std::fabs(cv::determinant(h)) < 1e-12) {
      return {StatusCode::kInvalidArgument, "homography: the four points are degenerate"};
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        image_from_view_(r, c) = h.at<double>(r, c);
      }
    }
  }
  cv::Mat map_x(height_px_, width_px_, CV_32FC1);
  cv::Mat map_y(height_px_, width_px_, CV_32FC1);
  valid_ = cv::Mat::zeros(height_px_, width_px_, CV_8UC1);
  const CameraIntrinsics& in = calibration_.intrinsics;
  footprint_ = cv::Mat::zeros(in.height_px, in.width_px, CV_8UC1);
  int seen = 0;
  for (int v = 0; v < height_px_; ++v) {
    for (int u = 0; u < width_px_; ++u) {
      const auto pixel = FloorToImage(ForwardOfRow(v), LeftOfColumn(u));
      // Unseen pixels read from far outside the frame, so remap's constant border fills them.
      map_x.at<float>(v, u) = pixel ? static_cast<float>(pixel->x) : -100.0f;
      map_y.at<float>(v, u) = pixel ? static_cast<float>(pixel->y) : -100.0f;
      if (pixel) {
        valid_.at<std::uint8_t>(v, u) = 255;
        ++seen;
        const int x = static_cast<int>(std::floor(pixel->x));
        const int y = static_cast<int>(std::floor(pixel->y));
        for (int dy = 0; dy < 2; ++dy) {
          for (int dx = 0; dx < 2; ++dx) {
            if (x + dx < in.width_px && y + dy < in.height_px) {
              footprint_.at<std::uint8_t>(y + dy, x + dx) = 255;
            }
          }
        }
      }
    }
  }
  if (seen < width_px_ * height_px_ / 4) {
    return {StatusCode::kInvalidArgument,
            "view: the camera sees under a quarter of the bird's-eye area; check the mount, "
            "the homography and the extent"};
  }
  // Fixed point: remap then reads integer offsets and a 5-bit interpolation table, about
  // twice as fast as float maps.
  cv::convertMaps(map_x, map_y, map_xy_, map_frac_, CV_16SC2);
  // Its own remap's tables (some 300 KB) only where it runs: with vectors (see Warp). On the
  // Jetson that is NEON, the same per-pixel reads as cv::remap's own NEON loop, without the
  // blocks and border tests that cv::remap redoes every frame.
  if (CpuVectorWidth() != VectorWidth::kNone) {
    remap_ = BilinearRemap(map_xy_, map_frac_, {in.width_px, in.height_px});
  }
  return Status::Ok();
}

void BirdsEyeView::Warp(const cv::Mat& frame, cv::Mat& view) const {
  if (remap_.vectorised() && remap_.Accepts(frame)) {
    remap_.Apply(frame, view);
    return;
  }
  cv::remap(frame, view, map_xy_, map_frac_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
}

}  // namespace cyclops::perception
