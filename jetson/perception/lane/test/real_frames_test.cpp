// The lane detector on real road frames (shared/data/udacity/test_images: 8 highway frames
// from a dash camera, 1280x720, resized to 640x480 as the trucks' camera delivers them), with
// the calibration file written for that camera. Overlays go to the test's build folder.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cyclops/perception/lane_detector.hpp"
#include "cyclops/perception/lane_overlay.hpp"

namespace cyclops::perception {
namespace {

namespace fs = std::filesystem;

TEST(RealFrames, BothEgoLinesFoundOnEveryUdacityTestImage) {
  const fs::path images = fs::path(CYCLOPS_SHARED_DATA) / "udacity" / "test_images";
  if (!fs::is_directory(images)) {
    GTEST_SKIP() << images << " is absent (set CYCLOPS_SHARED_DATA)";
  }
  const auto root =
      ConfigNode::Load(std::string(CYCLOPS_SOURCE_DIR) + "/config/perception/udacity_dashcam.yaml");
  ASSERT_TRUE(root.ok()) << root.status().message();
  const auto calibration = ParseBirdsEyeCalibration(*root);
  ASSERT_TRUE(calibration.ok()) << calibration.status().message();
  const auto params = ParseLaneDetectorParams(root->Child("lane"));
  ASSERT_TRUE(params.ok()) << params.status().message();
  auto bev = BirdsEyeView::Create(*calibration);
  ASSERT_TRUE(bev.ok()) << bev.status().message();
  const fs::path out = fs::path(CYCLOPS_TEST_OUTPUT_DIR) / "udacity_overlays";
  fs::create_directories(out);

  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(images)) {
    if (entry.path().extension() == ".jpg") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 8u);
  for (const fs::path& file : files) {
    const cv::Mat raw = cv::imread(file.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(raw.empty()) << file;
    cv::Mat frame;
    cv::resize(raw, frame, {640, 480}, 0, 0, cv::INTER_AREA);
    LaneDetector detector(*bev, *params);
    const LaneDetection& d = detector.Process(frame, 0.0, std::nullopt);
    const double near_x = calibration->near_m;
    const double width =
        d.left.found && d.right.found ? d.left.fit.At(near_x) - d.right.fit.At(near_x) : 0.0;
    std::printf("%-20s valid %d left %d right %d width %.2f m offset %.2f m conf %.2f\n",
                file.filename().c_str(), d.valid, d.left.found, d.right.found, width,
                d.centre.At(near_x), d.confidence);
    cv::imwrite((out / (file.stem().string() + "_overlay.png")).string(),
                DrawLaneOverlay(detector, frame));
    EXPECT_TRUE(d.valid) << file << ": " << d.reject_reason;
    EXPECT_TRUE(d.left.found) << file;
    EXPECT_TRUE(d.right.found) << file;
    EXPECT_NEAR(width, 3.7, 0.6) << file;
  }
  std::printf("overlays in %s\n", out.c_str());
}

}  // namespace
}  // namespace cyclops::perception
