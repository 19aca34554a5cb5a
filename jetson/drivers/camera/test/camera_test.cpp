#include "cyclops/drivers/camera.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

namespace cyclops::drivers {
namespace {

using std::chrono::milliseconds;

class ImageDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("cyclops_camera_test_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void Write(const std::string& name, int width, int height, int level) {
    ASSERT_TRUE(
        cv::imwrite((dir_ / name).string(), cv::Mat(height, width, CV_8UC1, cv::Scalar(level))));
  }
  std::filesystem::path dir_;
  ManualClock clock_;
};

TEST_F(ImageDir, PlaysTheImagesInNameOrderAtItsPeriodAndLoops) {
  Write("b.png", 64, 48, 20);
  Write("a.png", 64, 48, 10);
  std::ofstream(dir_ / "notes.txt") << "not an image: skipped";
  auto camera = ImageSequenceCamera::Open(dir_, 64, 48, milliseconds(100), clock_);
  ASSERT_TRUE(camera.ok()) << camera.status().message();
  EXPECT_EQ((*camera)->size(), 2u);
  std::vector<int> levels;
  for (int k = 0; k < 6; ++k) {
    auto frame = (*camera)->Grab();
    ASSERT_TRUE(frame.ok());
    if (frame->has_value()) {
      EXPECT_EQ((*frame)->stamp, clock_.Now());
      levels.push_back((*frame)->image.at<std::uint8_t>(0, 0));
    }
    clock_.Advance(milliseconds(50));
  }
  EXPECT_EQ(levels, (std::vector<int>{10, 20, 10}));
}

TEST_F(ImageDir, RefusesImagesOfAnotherSizeThanTheCalibrations) {
  Write("a.png", 64, 48, 10);
  auto camera = ImageSequenceCamera::Open(dir_, 640, 480, milliseconds(33), clock_);
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.status().message().find("64 x 48"), std::string::npos);
  EXPECT_NE(camera.status().message().find("640 x 480"), std::string::npos);
}

TEST_F(ImageDir, RefusesADirectoryWithoutImages) {
  auto camera = OpenCamera("images:" + dir_.string(), 640, 480, milliseconds(33), clock_);
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.status().message().find("no PNG or JPEG"), std::string::npos);
}

// (Opening a real capture is not tested here: GStreamer's initialisation leaks by design, which
// the sanitizers of the test build would report.)
TEST(VideoCamera, AVideoFileThatDoesNotExistIsAnErrorNamingIt) {
  ManualClock clock;
  auto camera = OpenCamera("/nonexistent/camera.avi", 640, 480, milliseconds(33), clock);
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.status().message().find("/nonexistent/camera.avi"), std::string::npos);
}

}  // namespace
}  // namespace cyclops::drivers
