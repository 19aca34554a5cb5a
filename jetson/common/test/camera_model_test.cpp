#include "cyclops/common/camera_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <random>
#include <vector>

namespace cyclops {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

cv::Matx33d CameraMatrix(const CameraIntrinsics& in) {
  return {in.fx_px, 0.0, in.cx_px, 0.0, in.fy_px, in.cy_px, 0.0, 0.0, 1.0};
}

// Points in front of the camera, at most `max_angle` off axis, at 0.2 to 5 m.
std::vector<cv::Point3d> RandomPoints(double max_angle_rad, int count) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0.0, max_angle_rad);
  std::uniform_real_distribution<double> azimuth(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> range(0.2, 5.0);
  std::vector<cv::Point3d> points;
  for (int i = 0; i < count; ++i) {
    const double t = angle(rng);
    const double a = azimuth(rng);
    const double r = range(rng);
    points.emplace_back(r * std::sin(t) * std::cos(a), r * std::sin(t) * std::sin(a),
                        r * std::cos(t));
  }
  return points;
}

TEST(CameraModel, BrownProjectsAsOpenCvDoes) {
  CameraIntrinsics in = CameraIntrinsics::OriginalTruck(1);
  in.p1 = 1.5e-3;
  in.p2 = -8e-4;
  const CameraModel model(in);
  const auto points = RandomPoints(50.0 * kDeg, 500);
  std::vector<cv::Point2d> expected;
  const cv::Vec<double, 5> dist(in.k[0], in.k[1], in.p1, in.p2, in.k[2]);
  cv::projectPoints(points, cv::Vec3d::zeros(), cv::Vec3d::zeros(), CameraMatrix(in), dist,
                    expected);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto pixel = model.Project({points[i].x, points[i].y, points[i].z});
    ASSERT_TRUE(pixel.has_value()) << i;
    EXPECT_NEAR(pixel->x(), expected[i].x, 1e-7);
    EXPECT_NEAR(pixel->y(), expected[i].y, 1e-7);
  }
}

TEST(CameraModel, KannalaBrandtProjectsAsCvFisheyeDoes) {
  CameraIntrinsics in = CameraIntrinsics::WideLens();
  in.k = {-0.02, -0.01, 0.002, -0.0005};
  const CameraModel model(in);
  const auto points = RandomPoints(85.0 * kDeg, 500);
  std::vector<cv::Point2d> expected;
  cv::fisheye::projectPoints(points, expected, cv::Vec3d::zeros(), cv::Vec3d::zeros(),
                             CameraMatrix(in), cv::Vec4d(in.k[0], in.k[1], in.k[2], in.k[3]));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto pixel = model.Project({points[i].x, points[i].y, points[i].z});
    ASSERT_TRUE(pixel.has_value()) << i;
    EXPECT_NEAR(pixel->x(), expected[i].x, 1e-7);
    EXPECT_NEAR(pixel->y(), expected[i].y, 1e-7);
  }
}

// Every pixel the model accepts back-projects to a ray that projects onto the same pixel.
void ExpectRoundTrip(const CameraModel& model, int* valid_pixels) {
  const auto& in = model.intrinsics();
  *valid_pixels = 0;
  for (int v = 0; v < in.height_px; v += 3) {
    for (int u = 0; u < in.width_px; u += 3) {
      const Eigen::Vector2d pixel(u, v);
      const auto ray = model.Unproject(pixel);
      if (!ray) {
        continue;
      }
      ++*valid_pixels;
      ASSERT_NEAR(ray->norm(), 1.0, 1e-12);
      const auto back = model.Project(*ray * 1.7);
      ASSERT_TRUE(back.has_value()) << u << "," << v;
      ASSERT_NEAR((*back - pixel).norm(), 0.0, 1e-6) << u << "," << v;
    }
  }
}

TEST(CameraModel, BackProjectionInvertsProjection) {
  int valid = 0;
  ExpectRoundTrip(CameraModel(CameraIntrinsics::WideLens()), &valid);
  EXPECT_EQ(valid, 214 * 160);  // the whole frame
  CameraIntrinsics tangential = CameraIntrinsics::OriginalTruck(0);
  tangential.p1 = 1e-3;
  tangential.p2 = 5e-4;
  for (const CameraIntrinsics& in : {CameraIntrinsics::OriginalTruck(0), tangential}) {
    ExpectRoundTrip(CameraModel(in), &valid);
    EXPECT_GT(valid, 20000);
    EXPECT_LT(valid, 214 * 160);
  }
}

TEST(CameraModel, TheTrucksBrownCalibrationIsValidInsideADiskOnly) {
  // shared/reference/perception-and-simulation.md 5.1: r_d stops growing 55 degrees off axis,
  // 299 px from the centre at f = 329.
  const CameraModel model(CameraIntrinsics::OriginalTruck(0));
  EXPECT_NEAR(model.max_field_angle_rad() / kDeg, 55.26, 0.01);
  EXPECT_FALSE(model.Unproject({0.0, 0.0}).has_value());  // a corner
  EXPECT_FALSE(model.Unproject({320.0 + 300.0, 240.0}).has_value());
  EXPECT_TRUE(model.Unproject({320.0 + 298.0, 240.0}).has_value());
  EXPECT_FALSE(model.Project({std::tan(60.0 * kDeg), 0.0, 1.0}).has_value());
  EXPECT_FALSE(model.Project({0.0, 0.0, -1.0}).has_value());
  const auto edge = model.Project({std::tan(55.0 * kDeg), 0.0, 1.0});
  ASSERT_TRUE(edge.has_value());
  EXPECT_NEAR(edge->x(), 320.0 + 299.2, 0.5);
}

TEST(CameraModel, TheWideLensMatchesTheCalibrationInsideItsDisk) {
  const CameraModel brown(CameraIntrinsics::OriginalTruck(0));
  const CameraModel wide(CameraIntrinsics::WideLens());
  double worst_px = 0.0;
  for (double t = 0.0; t <= 50.0 * kDeg; t += 0.1 * kDeg) {
    const Eigen::Vector3d ray(std::sin(t) * 0.6, std::sin(t) * 0.8, std::cos(t));
    worst_px = std::max(worst_px, (*brown.Project(ray) - *wide.Project(ray)).norm());
  }
  EXPECT_LT(worst_px, 0.35);
  // Beyond 90 degrees off axis the fisheye still images (the lens is sold as 180 degrees).
  EXPECT_GT(wide.max_field_angle_rad(), 100.0 * kDeg);
  EXPECT_TRUE(wide.Project({1.0, 0.0, -0.1}).has_value());
}

TEST(CameraModel, ValidationNamesTheProblem) {
  CameraIntrinsics in;
  EXPECT_TRUE(in.Validate().ok());
  in.fx_px = 0.0;
  EXPECT_NE(in.Validate().message().find("focal"), std::string::npos);
  in = CameraIntrinsics();
  in.cx_px = 700.0;
  EXPECT_NE(in.Validate().message().find("principal point"), std::string::npos);
  in = CameraIntrinsics();
  in.width_px = 0;
  EXPECT_FALSE(in.Validate().ok());
}

}  // namespace
}  // namespace cyclops
