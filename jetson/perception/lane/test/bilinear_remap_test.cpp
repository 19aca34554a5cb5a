#include "cyclops/perception/bilinear_remap.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "cyclops/common/testing/vector_paths.hpp"
#include "cyclops/perception/birds_eye.hpp"
#include "sim_scene.hpp"

namespace cyclops::perception {
namespace {

cv::Mat RandomFrame(cv::Size size, int type, std::uint32_t seed) {
  cv::Mat frame(size, type);
  std::mt19937 rng(seed);
  for (std::size_t i = 0; i < frame.total() * frame.elemSize(); ++i) {
    frame.data[i] = static_cast<std::uint8_t>(rng());
  }
  return frame;
}

// Maps that reach every fraction and every border: reads wholly inside, straddling each edge
// and corner by up to three pixels, and far outside (the view's unseen pixels).
void EdgeCaseMaps(cv::Size frame, cv::Size view, cv::Mat& map_xy, cv::Mat& map_frac) {
  cv::Mat map_x(view, CV_32FC1);
  cv::Mat map_y(view, CV_32FC1);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> x_of(-3.0f, static_cast<float>(frame.width) + 3.0f);
  std::uniform_real_distribution<float> y_of(-3.0f, static_cast<float>(frame.height) + 3.0f);
  for (int v = 0; v < view.height; ++v) {
    for (int u = 0; u < view.width; ++u) {
      float x = x_of(rng);
      float y = y_of(rng);
      if ((u + v) % 5 == 0) {  // near the frame's last pixels, where 4-byte reads would overrun
        x = static_cast<float>(frame.width) - 4.0f +
            3.5f * static_cast<float>(rng() % 1000) / 1000.0f;
        y = static_cast<float>(frame.height) - 2.0f + static_cast<float>(rng() % 1000) / 1000.0f;
      }
      if ((u * 7 + v) % 13 == 0) {
        x = -100.0f;
        y = -100.0f;
      }
      map_x.at<float>(v, u) = x;
      map_y.at<float>(v, u) = y;
    }
  }
  cv::convertMaps(map_x, map_y, map_xy, map_frac, CV_16SC2);
}

// Each vector path (and the scalar one) against OpenCV's own remap.
class BilinearRemapPath : public VectorPathTest {};

TEST_P(BilinearRemapPath, EqualsCvRemapBitForBitAtEveryFractionAndBorder) {
  const cv::Size frame_size(640, 480);
  // An odd width: the vector path's last pixels of the view are done one by one.
  const cv::Size view_size(203, 97);
  cv::Mat map_xy;
  cv::Mat map_frac;
  EdgeCaseMaps(frame_size, view_size, map_xy, map_frac);
  std::vector<int> fractions(1024, 0);
  for (int v = 0; v < view_size.height; ++v) {
    for (int u = 0; u < view_size.width; ++u) {
      ++fractions[map_frac.at<std::uint16_t>(v, u) & 1023];
    }
  }
  ASSERT_EQ(std::count(fractions.begin(), fractions.end(), 0), 0) << "a fraction is untested";

  BilinearRemap remap(map_xy, map_frac, frame_size);
  remap.AllowVectors(GetParam());
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const cv::Mat frame = RandomFrame(frame_size, CV_8UC1, seed);
    ASSERT_TRUE(remap.Accepts(frame));
    cv::Mat expected;
    cv::remap(frame, expected, map_xy, map_frac, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
              cv::Scalar(0));
    cv::Mat mine;
    remap.Apply(frame, mine);
    ASSERT_EQ(mine.size(), view_size);
    EXPECT_EQ(cv::countNonZero(mine != expected), 0) << "seed " << seed;
  }
}

// A smooth map, as a bird's-eye view's is: most sixteens' reads lie in a window of three rows
// (read with byte permutes where the kernels read windows), some do not, at every width.
TEST_P(BilinearRemapPath, EqualsCvRemapBitForBitOnSmoothMaps) {
  const cv::Size frame_size(640, 480);
  const cv::Size view_size(193, 120);
  cv::Mat map_x(view_size, CV_32FC1);
  cv::Mat map_y(view_size, CV_32FC1);
  for (int v = 0; v < view_size.height; ++v) {
    for (int u = 0; u < view_size.width; ++u) {
      const float x = static_cast<float>(u);
      const float y = static_cast<float>(v);
      // Columns spread from 1.1 to 3.6 frame pixels a view pixel down the view; rows curve by
      // up to a few pixels across it; the last rows reach the frame's bottom edge.
      map_x.at<float>(v, u) = 320.0f + (x - 96.0f) * (1.1f + 0.021f * y);
      map_y.at<float>(v, u) =
          120.0f + 3.0f * y + 0.0004f * (x - 96.0f) * (x - 96.0f) * (1.0f + y / 40.0f);
    }
  }
  cv::Mat map_xy;
  cv::Mat map_frac;
  cv::convertMaps(map_x, map_y, map_xy, map_frac, CV_16SC2);
  BilinearRemap remap(map_xy, map_frac, frame_size);
  remap.AllowVectors(GetParam());
  for (std::uint32_t seed = 4; seed <= 5; ++seed) {
    const cv::Mat frame = RandomFrame(frame_size, CV_8UC1, seed);
    cv::Mat expected;
    cv::remap(frame, expected, map_xy, map_frac, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
              cv::Scalar(0));
    cv::Mat mine;
    remap.Apply(frame, mine);
    EXPECT_EQ(cv::countNonZero(mine != expected), 0) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, BilinearRemapPath, AllVectorPaths(), VectorPathName);

TEST(BilinearRemap, RefusesFramesItWasNotMadeFor) {
  cv::Mat map_xy;
  cv::Mat map_frac;
  EdgeCaseMaps({640, 480}, {32, 16}, map_xy, map_frac);
  const BilinearRemap remap(map_xy, map_frac, {640, 480});
  EXPECT_TRUE(remap.Accepts(cv::Mat::zeros(480, 640, CV_8UC1)));
  EXPECT_FALSE(remap.Accepts(cv::Mat::zeros(480, 640, CV_8UC3)));
  EXPECT_FALSE(remap.Accepts(cv::Mat::zeros(240, 320, CV_8UC1)));
  const cv::Mat wider = cv::Mat::zeros(480, 700, CV_8UC1);
  EXPECT_FALSE(remap.Accepts(wider.colRange(0, 640)));  // rows not back to back
  EXPECT_FALSE(BilinearRemap().Accepts(cv::Mat::zeros(480, 640, CV_8UC1)));
}

// The bird's-eye view takes the fast path for grey frames and cv::remap for colour ones: the
// two give the same view of the same pixels.
TEST(BilinearRemap, TheBirdsEyeViewOfAGreyFrameIsItsColourViewsChannel) {
  const testing::SimScene scene;
  const auto bev = BirdsEyeView::Create(scene.calibration());
  ASSERT_TRUE(bev.ok()) << bev.status().message();
  const cv::Mat colour = RandomFrame({640, 480}, CV_8UC3, 5);
  cv::Mat grey;
  cv::extractChannel(colour, grey, 1);
  cv::Mat colour_view;
  bev->Warp(colour, colour_view);
  cv::Mat expected;
  cv::extractChannel(colour_view, expected, 1);
  cv::Mat view;
  bev->Warp(grey, view);
  ASSERT_EQ(view.size(), expected.size());
  EXPECT_EQ(cv::countNonZero(view != expected), 0);
  EXPECT_GT(cv::countNonZero(view), view.total() / 2);
}

}  // namespace
}  // namespace cyclops::perception
