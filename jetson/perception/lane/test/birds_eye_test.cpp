#include "cyclops/perception/birds_eye.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "sim_scene.hpp"

namespace cyclops::perception {
namespace {

using testing::SimScene;

TEST(BirdsEyeView, FloorPointsImageWhereTheRendererProjectsThem) {
  for (const CameraIntrinsics& lens :
       {CameraIntrinsics::WideLens(), CameraIntrinsics::OriginalTruck(1)}) {
    sim::CameraConfig camera;
    camera.intrinsics = lens;
    const SimScene scene(camera);
    const auto bev = BirdsEyeView::Create(scene.calibration());
    ASSERT_TRUE(bev.ok()) << bev.status().message();
    const Pose2 truck{{2.0, -1.0}, 0.4};
    int compared = 0;
    for (double x = 0.6; x < 1.5; x += 0.1) {
      for (double y = -0.3; y <= 0.31; y += 0.1) {
        const auto mine = bev->FloorToImage(x, y);
        const Vec2 w =
            truck.position + x * UnitVector(truck.heading_rad) + y * LeftNormal(truck.heading_rad);
        const auto truth = scene.Project(truck, {w.x_m, w.y_m, 0.0});
        ASSERT_EQ(mine.has_value(), truth.has_value()) << x << ", " << y;
        if (mine) {
          EXPECT_NEAR(mine->x, truth->x(), 1e-6);
          EXPECT_NEAR(mine->y, truth->y(), 1e-6);
          ++compared;
        }
      }
    }
    EXPECT_GT(compared, 30);
  }
}

TEST(BirdsEyeView, RenderedLaneLinesLandOnTheirMetricColumns) {
  sim::CameraConfig camera;
  camera.vignetting = 0.0;
  camera.noise_dn = 0.0;
  SimScene scene(camera, 7, {.mottle = 0.0});
  const auto bev = BirdsEyeView::Create(scene.calibration());
  ASSERT_TRUE(bev.ok()) << bev.status().message();
  // On the straight, centred in the inner lane: its lines are 0.175 m either side.
  const cv::Mat& frame = scene.Render(scene.TruckAt(2.0, 0.0, 0.0));
  cv::Mat view;
  bev->Warp(frame, view);
  ASSERT_EQ(view.cols, bev->width_px());
  // The lane's left line is solid; its right one, the divider, is dashed: rows where a dash is.
  int checked = 0;
  for (const double row : {20.0, 60.0, 120.0, 180.0, 220.0}) {
    const int v = static_cast<int>(row);
    for (const double y_line : {0.175, -0.175}) {
      const double u_expected = bev->ColumnOfLeft(y_line);
      // The level-weighted centroid of the paint around the expected column.
      double sum = 0.0;
      double weight = 0.0;
      for (int u = static_cast<int>(u_expected) - 8; u <= static_cast<int>(u_expected) + 8; ++u) {
        const double excess = std::max(0.0, view.at<std::uint8_t>(v, u) - 100.0);
        sum += excess * u;
        weight += excess;
      }
      if (y_line > 0.0) {
        ASSERT_GT(weight, 0.0) << "no paint on row " << v << " at " << y_line;
      }
      if (weight > 0.0) {
        EXPECT_NEAR(sum / weight, u_expected, 0.5) << "row " << v << " line " << y_line;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 7);
}

TEST(BirdsEyeView, AHomographyThroughFourFloorPointsMatchesTheMount) {
  sim::CameraConfig camera;
  const SimScene scene(camera);
  const BirdsEyeCalibration mount = scene.calibration();
  const auto by_mount = BirdsEyeView::Create(mount);
  ASSERT_TRUE(by_mount.ok());
  // The four points a user would click in an undistorted image, computed from the mount.
  const CameraModel pinhole([&] {
    CameraIntrinsics in = mount.intrinsics;
    in.model = LensModel::kBrown;
    in.k = {0, 0, 0, 0};
    return in;
  }());
  BirdsEyeCalibration h = mount;
  h.kind = BirdsEyeCalibration::Kind::kHomography;
  HomographyWarp warp;
  const Eigen::Matrix3d camera_from_vehicle = mount.pose.VehicleFromCamera().transpose();
  const std::array<cv::Point2d, 4> floor = {cv::Point2d{1.4, 0.2}, cv::Point2d{0.7, 0.2},
                                            cv::Point2d{0.7, -0.2}, cv::Point2d{1.4, -0.2}};
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d p =
        camera_from_vehicle * Eigen::Vector3d(floor[i].x - mount.pose.forward_m,
                                              floor[i].y - mount.pose.left_m, -mount.pose.height_m);
    const auto px = pinhole.Project(p);
    ASSERT_TRUE(px.has_value());
    warp.image_px[i] = {px->x(), px->y()};
    warp.floor_m[i] = floor[i];
  }
  h.warp = warp;
  const auto by_homography = BirdsEyeView::Create(h);
  ASSERT_TRUE(by_homography.ok()) << by_homography.status().message();
  for (double x = 0.8; x < 1.4; x += 0.15) {
    for (double y = -0.25; y <= 0.25; y += 0.125) {
      const auto a = by_mount->FloorToImage(x, y);
      const auto b = by_homography->FloorToImage(x, y);
      ASSERT_TRUE(a && b);
      EXPECT_NEAR(a->x, b->x, 1e-3);
      EXPECT_NEAR(a->y, b->y, 1e-3);
    }
  }
}

TEST(BirdsEyeView, RefusesAViewTheCameraCannotSee) {
  BirdsEyeCalibration c;
  c.near_m = -3.0;  // behind the truck
  c.far_m = -1.0;
  const auto bev = BirdsEyeView::Create(c);
  ASSERT_FALSE(bev.ok());
  EXPECT_NE(bev.status().message().find("quarter"), std::string::npos);
  BirdsEyeCalibration inverted;
  inverted.far_m = 0.2;
  EXPECT_FALSE(BirdsEyeView::Create(inverted).ok());
}

}  // namespace
}  // namespace cyclops::perception
