// Chessboard views rendered through a known lens (the repository's own CameraModel, not
// OpenCV's), so the calibration is checked against an independent implementation of each model.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "cyclops/perception/calibration.hpp"

namespace cyclops::perception {
namespace {

constexpr ChessboardSpec kBoard{.cols = 9, .rows = 6, .square_m = 0.025};
constexpr int kTexelsPerSquare = 32;

// The printed board: (cols + 1) x (rows + 1) squares inside a one-square white margin, softened
// so that sampling it at about one texel per pixel does not alias the edges.
cv::Mat BoardTexture() {
  const int squares_x = kBoard.cols + 1;
  const int squares_y = kBoard.rows + 1;
  cv::Mat texture((squares_y + 2) * kTexelsPerSquare, (squares_x + 2) * kTexelsPerSquare, CV_8UC1,
                  cv::Scalar(230));
  for (int r = 0; r < squares_y; ++r) {
    for (int c = 0; c < squares_x; ++c) {
      if ((r + c) % 2 == 0) {
        texture(cv::Rect((c + 1) * kTexelsPerSquare, (r + 1) * kTexelsPerSquare, kTexelsPerSquare,
                         kTexelsPerSquare))
            .setTo(25);
      }
    }
  }
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 1.0);
  return texture;
}

struct Pose {
  cv::Matx33d rotation;  // board to camera
  cv::Vec3d translation_m;
};

cv::Matx33d Rotation(double about_x_rad, double about_y_rad, double about_z_rad) {
  cv::Matx33d r;
  cv::Rodrigues(cv::Vec3d(about_x_rad, 0, 0), r);
  cv::Matx33d ry;
  cv::Rodrigues(cv::Vec3d(0, about_y_rad, 0), ry);
  cv::Matx33d rz;
  cv::Rodrigues(cv::Vec3d(0, 0, about_z_rad), rz);
  return rz * ry * r;
}

// Board centres spread over the field and tilted both ways, the coverage the distortion terms
// need; `spread` is the tangent of the outer centres' angle off axis, horizontally.
std::vector<Pose> Poses(double spread) {
  const double deg = std::numbers::pi / 180.0;
  const cv::Vec3d board_centre((kBoard.cols - 1) * kBoard.square_m / 2.0,
                               (kBoard.rows - 1) * kBoard.square_m / 2.0, 0.0);
  std::vector<Pose> poses;
  int n = 0;
  for (const double dy : {-0.75 * spread, 0.0, 0.75 * spread}) {
    for (const double dx : {-spread, 0.0, spread}) {
      const double distance_m = 0.34 + 0.03 * (n % 3);
      const double tilt_x = (n % 2 == 0 ? 1.0 : -1.0) * (10.0 + 4.0 * (n % 4)) * deg - 0.5 * dy;
      const double tilt_y = (n % 3 == 0 ? -1.0 : 1.0) * (8.0 + 3.0 * (n % 5)) * deg + 0.5 * dx;
      const cv::Matx33d r = Rotation(tilt_x, tilt_y, (n % 5 - 2) * 4.0 * deg);
      const cv::Vec3d centre = cv::normalize(cv::Vec3d(dx, dy, 1.0)) * distance_m;
      poses.push_back({r, centre - r * board_centre});
      ++n;
    }
  }
  // Two frontal views close up and far away.
  for (const double distance_m : {0.3, 0.5}) {
    const cv::Matx33d r = Rotation(5.0 * deg, -6.0 * deg, 0.0);
    poses.push_back({r, cv::Vec3d(0, 0, distance_m) - r * board_centre});
  }
  return poses;
}

std::size_t Index(int u, int v, int width_px) {
  return static_cast<std::size_t>(v) * static_cast<std::size_t>(width_px) +
         static_cast<std::size_t>(u);
}

// For each pixel, the unit ray it images (zero where the model has no valid ray).
std::vector<cv::Vec3d> Rays(const CameraModel& model) {
  const CameraIntrinsics& in = model.intrinsics();
  std::vector<cv::Vec3d> rays(static_cast<std::size_t>(in.width_px * in.height_px));
  for (int v = 0; v < in.height_px; ++v) {
    for (int u = 0; u < in.width_px; ++u) {
      if (const auto ray = model.Unproject(Eigen::Vector2d(u, v))) {
        rays[Index(u, v, in.width_px)] = {ray->x(), ray->y(), ray->z()};
      }
    }
  }
  return rays;
}

cv::Mat Render(const std::vector<cv::Vec3d>& rays, const CameraIntrinsics& in, const Pose& pose,
               const cv::Mat& texture, cv::RNG& rng) {
  cv::Mat map_x(in.height_px, in.width_px, CV_32FC1, cv::Scalar(-1.0));
  cv::Mat map_y(in.height_px, in.width_px, CV_32FC1, cv::Scalar(-1.0));
  const cv::Vec3d normal(pose.rotation(0, 2), pose.rotation(1, 2), pose.rotation(2, 2));
  const double plane = normal.dot(pose.translation_m);
  const double texels_per_m = kTexelsPerSquare / kBoard.square_m;
  // Inner corner (0, 0) lies two squares in from the texture's edge (margin + first square).
  const double origin_texels = 2.0 * kTexelsPerSquare - 0.5;
  const cv::Matx33d to_board = pose.rotation.t();
  for (int v = 0; v < in.height_px; ++v) {
    for (int u = 0; u < in.width_px; ++u) {
      const cv::Vec3d& ray = rays[Index(u, v, in.width_px)];
      const double along = normal.dot(ray);
      if (ray[2] == 0.0 || std::fabs(along) < 1e-9 || plane / along <= 0.0) {
        continue;
      }
      const cv::Vec3d board = to_board * (ray * (plane / along) - pose.translation_m);
      map_x.at<float>(v, u) = static_cast<float>(board[0] * texels_per_m + origin_texels);
      map_y.at<float>(v, u) = static_cast<float>(board[1] * texels_per_m + origin_texels);
    }
  }
  cv::Mat image;
  cv::remap(texture, image, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(128));
  cv::Mat noise(image.size(), CV_16SC1);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat noisy;
  image.convertTo(noisy, CV_16SC1);
  noisy += noise;
  noisy.convertTo(image, CV_8UC1);
  return image;
}

std::vector<cv::Mat> RenderViews(const CameraIntrinsics& in, double spread) {
  const CameraModel model(in);
  const std::vector<cv::Vec3d> rays = Rays(model);
  const cv::Mat texture = BoardTexture();
  cv::RNG rng(7);
  std::vector<cv::Mat> views;
  for (const Pose& pose : Poses(spread)) {
    views.push_back(Render(rays, in, pose, texture, rng));
  }
  return views;
}

void ExpectRecovered(const CameraIntrinsics& truth, const CalibrationResult& r, const char* name) {
  const CameraIntrinsics& in = r.intrinsics;
  const double fx_error = (in.fx_px - truth.fx_px) / truth.fx_px;
  const double fy_error = (in.fy_px - truth.fy_px) / truth.fy_px;
  std::printf(
      "%s: %d of %zu views; fx %.3f (%+.3f%%) fy %.3f (%+.3f%%) cx %.2f cy %.2f px; "
      "k %.4f %.4f %.4f %.4f (true %.4f %.4f %.4f %.4f); rms %.3f px\n",
      name, r.views_used, r.views.size(), in.fx_px, 100.0 * fx_error, in.fy_px, 100.0 * fy_error,
      in.cx_px, in.cy_px, in.k[0], in.k[1], in.k[2], in.k[3], truth.k[0], truth.k[1], truth.k[2],
      truth.k[3], r.rms_px);
  EXPECT_EQ(r.views_used, static_cast<int>(r.views.size()));
  EXPECT_LT(std::fabs(fx_error), 0.01);
  EXPECT_LT(std::fabs(fy_error), 0.01);
  EXPECT_NEAR(in.cx_px, truth.cx_px, 3.0);
  EXPECT_NEAR(in.cy_px, truth.cy_px, 3.0);
  EXPECT_LT(r.rms_px, 0.3);
  for (std::size_t i = 0; i < r.views.size(); ++i) {
    EXPECT_TRUE(r.views[i].found) << "view " << i;
    EXPECT_LT(r.views[i].rms_px, 0.5) << "view " << i;
  }
  EXPECT_EQ(in.model, truth.model);
  EXPECT_EQ(in.width_px, truth.width_px);
  EXPECT_EQ(in.height_px, truth.height_px);
}

TEST(SyntheticCalibration, RecoversBrownIntrinsics) {
  const CameraIntrinsics truth = CameraIntrinsics::OriginalTruck(0);
  // The trucks' Brown fit folds back at 55 degrees off axis, so the boards stay within ~45.
  const std::vector<cv::Mat> views = RenderViews(truth, 0.45);
  const Result<CalibrationResult> r = CalibrateChessboard(views, kBoard, LensModel::kBrown);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ExpectRecovered(truth, *r, "brown");
}

TEST(SyntheticCalibration, RecoversKannalaBrandtIntrinsics) {
  const CameraIntrinsics truth = CameraIntrinsics::WideLens();
  const std::vector<cv::Mat> views = RenderViews(truth, 0.6);
  const Result<CalibrationResult> r = CalibrateChessboard(views, kBoard, LensModel::kKannalaBrandt);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ExpectRecovered(truth, *r, "kannala_brandt");
}

TEST(SyntheticCalibration, UndistortedBoardRowsAreStraight) {
  const CameraIntrinsics truth = CameraIntrinsics::OriginalTruck(0);
  const CameraModel model(truth);
  const cv::Mat texture = BoardTexture();
  cv::RNG rng(3);
  // Off centre, where the distortion bends the rows by several pixels.
  const cv::Matx33d rotation = Rotation(0.1, -0.15, 0.05);
  const Pose pose{rotation, cv::normalize(cv::Vec3d(-0.3, -0.2, 1.0)) * 0.36 -
                                rotation * cv::Vec3d(0.1, 0.0625, 0.0)};
  const cv::Mat view = Render(Rays(model), truth, pose, texture, rng);

  const auto worst_bend_px = [](const std::vector<cv::Point2f>& corners) {
    double worst = 0.0;
    for (int r = 0; r < kBoard.rows; ++r) {
      const auto first = corners.begin() + static_cast<std::ptrdiff_t>(r) * kBoard.cols;
      const std::vector<cv::Point2f> row(first, first + kBoard.cols);
      cv::Vec4f line;
      cv::fitLine(row, line, cv::DIST_L2, 0, 0.01, 0.01);
      for (const cv::Point2f& p : row) {
        // Distance from the fitted line (direction (vx, vy) through (x0, y0)).
        const double d =
            std::fabs(static_cast<double>((p.x - line[2]) * line[1] - (p.y - line[3]) * line[0]));
        worst = std::max(worst, d);
      }
    }
    return worst;
  };
  const std::vector<cv::Point2f> distorted = FindChessboard(view, kBoard);
  ASSERT_FALSE(distorted.empty());
  const cv::Mat straight = Undistort(view, truth);
  ASSERT_EQ(straight.size(), view.size());
  const std::vector<cv::Point2f> undistorted = FindChessboard(straight, kBoard);
  ASSERT_FALSE(undistorted.empty());
  EXPECT_GT(worst_bend_px(distorted), 1.0);
  EXPECT_LT(worst_bend_px(undistorted), 0.3);
}

TEST(SyntheticCalibration, TooFewViewsIsAnError) {
  const std::vector<cv::Mat> views = RenderViews(CameraIntrinsics::WideLens(), 0.6);
  const std::vector<cv::Mat> few(views.begin(), views.begin() + 3);
  const Result<CalibrationResult> r = CalibrateChessboard(few, kBoard, LensModel::kKannalaBrandt);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(r.status().message().find("found in 3 of 3"), std::string::npos)
      << r.status().message();
}

TEST(SyntheticCalibration, BadInputIsRefused) {
  const std::vector<cv::Mat> mixed = {cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)),
                                      cv::Mat(240, 320, CV_8UC1, cv::Scalar(0))};
  const Result<CalibrationResult> sizes = CalibrateChessboard(mixed, kBoard, LensModel::kBrown);
  ASSERT_FALSE(sizes.ok());
  EXPECT_EQ(sizes.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(sizes.status().message().find("image 1"), std::string::npos);

  const std::vector<cv::Mat> none;
  EXPECT_FALSE(CalibrateChessboard(none, kBoard, LensModel::kBrown).ok());
  const std::vector<cv::Mat> blank(6, cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90)));
  const Result<CalibrationResult> nothing = CalibrateChessboard(blank, kBoard, LensModel::kBrown);
  ASSERT_FALSE(nothing.ok());
  EXPECT_EQ(nothing.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_FALSE(
      CalibrateChessboard(blank, {.cols = 6, .rows = 6, .square_m = 0.02}, LensModel::kBrown).ok());
}

}  // namespace
}  // namespace cyclops::perception
