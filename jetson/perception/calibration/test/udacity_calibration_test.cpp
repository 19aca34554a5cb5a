// The Udacity "advanced lane finding" calibration set: 20 photos of a 9 x 6 board at 1280 x 720.
// Reference (shared/reference/perception-and-simulation.md 2.1): the board is found on 17 of
// the 20 (1, 4 and 5 have corners cut off), fx 1157.8, fy 1152.8, cx 667.1, cy 386.1, RMS 1.03.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "cyclops/perception/calibration.hpp"

namespace cyclops::perception {
namespace {

const std::filesystem::path kDir =
    std::filesystem::path(CYCLOPS_SHARED_DATA) / "udacity/camera_cal";

TEST(UdacityCalibration, FindsSeventeenBoardsAndTheReferenceFocalLengths) {
  if (!std::filesystem::is_directory(kDir)) {
    GTEST_SKIP() << kDir << " is absent (set CYCLOPS_SHARED_DATA)";
  }
  std::vector<cv::Mat> images;
  for (int i = 1; i <= 20; ++i) {
    const std::string path = (kDir / ("calibration" + std::to_string(i) + ".jpg")).string();
    images.push_back(cv::imread(path, cv::IMREAD_COLOR));
    ASSERT_FALSE(images.back().empty()) << path;
  }

  // Full-resolution detection (the default): about 3 s for the 20 views here. Detecting at
  // 640 px wide halves that and finds the same 17 boards, but its refined corners fit worse
  // (RMS 0.95 against 0.89 px).
  const CalibrationOptions options;
  const auto start = std::chrono::steady_clock::now();
  const Result<CalibrationResult> r = CalibrateChessboard(
      images, {.cols = 9, .rows = 6, .square_m = 0.025}, LensModel::kBrown, options);
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(r.ok()) << r.status().message();

  for (std::size_t i = 0; i < r->views.size(); ++i) {
    std::printf("calibration%zu.jpg: %s", i + 1, r->views[i].found ? "found" : "not found");
    if (r->views[i].found) {
      std::printf(", rms %.3f px", r->views[i].rms_px);
    }
    std::printf("\n");
  }
  const CameraIntrinsics& in = r->intrinsics;
  std::printf(
      "found %d of %zu; fx %.2f fy %.2f cx %.2f cy %.2f px; k1 %.4f k2 %.4f k3 %.4f p1 %.5f "
      "p2 %.5f; rms %.3f px; %.2f s\n",
      r->views_used, r->views.size(), in.fx_px, in.fy_px, in.cx_px, in.cy_px, in.k[0], in.k[1],
      in.k[2], in.p1, in.p2, r->rms_px, elapsed_s);

  EXPECT_EQ(r->views_used, 17);
  EXPECT_FALSE(r->views[0].found);
  EXPECT_FALSE(r->views[3].found);
  EXPECT_FALSE(r->views[4].found);
  EXPECT_NEAR(in.fx_px, 1157.8, 0.02 * 1157.8);
  EXPECT_NEAR(in.fy_px, 1152.8, 0.02 * 1152.8);
  EXPECT_NEAR(in.cx_px, 667.1, 15.0);
  EXPECT_NEAR(in.cy_px, 386.1, 15.0);
  EXPECT_LT(r->rms_px, 1.5);
  EXPECT_EQ(in.width_px, 1280);
  EXPECT_EQ(in.height_px, 720);
}

}  // namespace
}  // namespace cyclops::perception
