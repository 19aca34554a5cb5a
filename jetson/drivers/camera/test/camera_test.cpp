#include "cyclops/drivers/camera.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "cyclops/perception/mat_image.hpp"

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
      levels.push_back(perception::MatView((*frame)->image).at<std::uint8_t>(0, 0));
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
  auto camera = OpenCamera("images:" + dir_.string(), {640, 480, 30.0, ""}, clock_);
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.status().message().find("no PNG or JPEG"), std::string::npos);
}

TEST(VideoCamera, AVideoFileThatDoesNotExistIsAnErrorNamingIt) {
  ManualClock clock;
  auto camera = OpenCamera("/nonexistent/camera.avi", {640, 480, 30.0, ""}, clock);
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.status().message().find("/nonexistent/camera.avi"), std::string::npos);
}

// A video file (read through FFmpeg, never GStreamer, whose initialisation leaks by design
// and would trip the test build's sanitizers): frame k a flat grey of 10 k.
class VideoFile : public ImageDir {
 protected:
  std::string Make(int frames, int width = 64, int height = 48) {
    std::string path = (dir_ / "camera.avi").string();
    cv::VideoWriter writer(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0,
                           cv::Size(width, height), true);
    EXPECT_TRUE(writer.isOpened());
    for (int k = 0; k < frames; ++k) {
      writer.write(cv::Mat(height, width, CV_8UC3, cv::Scalar::all(10 * k)));
    }
    return path;
  }
  // Grabs every `poll` until the file ends; the frames taken.
  static std::vector<CameraFrame> Drain(CameraSource& camera, milliseconds poll) {
    std::vector<CameraFrame> frames;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < give_up) {
      auto frame = camera.Grab();
      if (!frame.ok()) {
        EXPECT_NE(frame.status().message().find("ended"), std::string::npos);
        break;
      }
      if (frame->has_value()) {
        frames.push_back(std::move(**frame));
      }
      std::this_thread::sleep_for(poll);
    }
    return frames;
  }
  SteadyClock steady_;
};

TEST_F(VideoFile, PlaysAtTheFrameRateWithCaptureStampsAndCountsEveryFrame) {
  const std::string path = Make(12);
  auto camera = OpenCamera(path, {64, 48, 60.0, ""}, steady_);
  ASSERT_TRUE(camera.ok()) << camera.status().message();
  const std::vector<CameraFrame> frames = Drain(**camera, milliseconds(2));
  const CameraCounters c = (*camera)->counters();
  EXPECT_EQ(c.captured, 12u);
  EXPECT_EQ(c.delivered, frames.size());
  EXPECT_EQ(c.delivered + c.skipped, c.captured);
  ASSERT_GE(frames.size(), 2u);
  for (std::size_t k = 1; k < frames.size(); ++k) {
    EXPECT_GT(frames[k].stamp, frames[k - 1].stamp);
    // Paced, not read as fast as the disk allows.
    EXPECT_GE(frames[k].stamp - frames[k - 1].stamp, milliseconds(10));
    EXPECT_GT(perception::MatView(frames[k].image).at<cv::Vec3b>(0, 0)[0],
              perception::MatView(frames[k - 1].image).at<cv::Vec3b>(0, 0)[0]);
  }
}

TEST_F(VideoFile, AProgramSlowerThanTheCameraGetsTheNewestFrameAndTheRestAreCountedSkipped) {
  const std::string path = Make(10);
  auto camera = OpenCamera(path, {64, 48, 100.0, ""}, steady_);
  ASSERT_TRUE(camera.ok()) << camera.status().message();
  const std::vector<CameraFrame> frames = Drain(**camera, milliseconds(45));
  const CameraCounters c = (*camera)->counters();
  EXPECT_EQ(c.captured, 10u);
  EXPECT_GT(c.skipped, 0u);
  EXPECT_EQ(c.delivered + c.skipped, 10u);
  ASSERT_FALSE(frames.empty());
  // The last frame of the file is never lost to its end.
  EXPECT_NEAR(perception::MatView(frames.back().image).at<cv::Vec3b>(0, 0)[0], 90, 4);
}

TEST_F(VideoFile, RefusesFramesOfAnotherSizeThanTheCalibrations) {
  const std::string path = Make(3, 80, 60);
  auto camera = OpenCamera(path, {64, 48, 60.0, ""}, steady_);
  ASSERT_TRUE(camera.ok());
  std::string error;
  for (int k = 0; k < 200 && error.empty(); ++k) {
    const auto frame = (*camera)->Grab();
    if (!frame.ok()) {
      error = frame.status().message();
    }
    std::this_thread::sleep_for(milliseconds(5));
  }
  EXPECT_NE(error.find("80 x 60"), std::string::npos) << error;
}

}  // namespace
}  // namespace cyclops::drivers
