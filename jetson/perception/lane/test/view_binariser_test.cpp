#include "cyclops/perception/view_binariser.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "cyclops/common/testing/vector_paths.hpp"

namespace cyclops::perception {
namespace {

// The lane detector's binarisation through OpenCV, the definition the binariser reproduces.
cv::Mat ThroughOpenCv(const cv::Mat& view, const cv::Mat& valid, const ViewBinariser::Params& p) {
  cv::Mat blurred = view;
  if (p.blur_kernel_px > 1) {
    cv::GaussianBlur(view, blurred, {p.blur_kernel_px, p.blur_kernel_px}, 0.0);
  }
  cv::Mat binary;
  if (p.adaptive) {
    cv::Mat mean;
    cv::boxFilter(blurred, mean, CV_8U, {p.box_px, p.box_px}, {-1, -1}, true, cv::BORDER_REPLICATE);
    cv::Mat diff;
    cv::subtract(blurred, mean, diff);
    cv::threshold(diff, binary, p.threshold_dn, 1, cv::THRESH_BINARY);
  } else {
    cv::threshold(blurred, binary, p.threshold_dn, 1, cv::THRESH_BINARY);
  }
  cv::bitwise_and(binary, valid, binary);
  return binary;
}

// Floor-like views: a mottled level with bright stripes and dark holes, so that every
// threshold cuts somewhere, and a valid mask with a blank region like the lens's edge.
void MakeView(cv::Size size, std::uint32_t seed, cv::Mat& view, cv::Mat& valid) {
  std::mt19937 rng(seed);
  view.create(size, CV_8UC1);
  valid.create(size, CV_8UC1);
  std::uniform_int_distribution<int> noise(-40, 40);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      int level = 90 + noise(rng);
      if ((u / 3) % 9 == 0) {
        level += 120;
      }
      if (rng() % 50 == 0) {
        level = static_cast<int>(rng() % 256);
      }
      view.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(level);
      valid.at<std::uint8_t>(v, u) = u + v > size.width / 4 && rng() % 97 != 0 ? 1 : 0;
    }
  }
}

// Each path (the loops built for each width, and for the baseline) against OpenCV.
class ViewBinariserPath : public VectorPathTest {};

TEST_P(ViewBinariserPath, EqualsOpenCvsBlurThresholdAndMaskBitForBit) {
  int compared = 0;
  for (const cv::Size size : {cv::Size(192, 272), cv::Size(37, 23), cv::Size(16, 16)}) {
    for (const int blur : {1, 3, 5}) {
      for (const bool adaptive : {true, false}) {
        for (const int box : {3, 25, 101}) {
          for (const int threshold : {0, 30, 128, 255}) {
            if (!adaptive && box != 3) {
              continue;  // the box plays no part
            }
            const ViewBinariser::Params p{blur, adaptive, box, threshold};
            ASSERT_TRUE(ViewBinariser::Supports(p));
            cv::Mat view;
            cv::Mat valid;
            MakeView(size, static_cast<std::uint32_t>(compared + 1), view, valid);
            ViewBinariser binariser(p);
            binariser.AllowVectors(GetParam());
            cv::Mat mine;
            binariser.Apply(view, valid, mine);
            const cv::Mat expected = ThroughOpenCv(view, valid, p);
            ASSERT_EQ(mine.size(), expected.size());
            ASSERT_EQ(cv::countNonZero(mine != expected), 0)
                << size << " blur " << blur << " adaptive " << adaptive << " box " << box
                << " threshold " << threshold;
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_EQ(compared, 3 * 3 * (3 * 4 + 4));
}

INSTANTIATE_TEST_SUITE_P(Paths, ViewBinariserPath, AllVectorPaths(), VectorPathName);

TEST(ViewBinariser, ReusedAcrossViewsOfOtherSizes) {
  const ViewBinariser::Params p{5, true, 25, 30};
  ViewBinariser binariser(p);
  for (const cv::Size size : {cv::Size(192, 272), cv::Size(40, 30), cv::Size(192, 272)}) {
    cv::Mat view;
    cv::Mat valid;
    MakeView(size, 9, view, valid);
    cv::Mat mine;
    binariser.Apply(view, valid, mine);
    EXPECT_EQ(cv::countNonZero(mine != ThroughOpenCv(view, valid, p)), 0) << size;
    EXPECT_GT(cv::countNonZero(mine), 0);
  }
}

TEST(ViewBinariser, LeavesOtherKernelsAndBoxesToOpenCv) {
  EXPECT_FALSE(ViewBinariser::Supports({7, true, 25, 30}));
  EXPECT_FALSE(ViewBinariser::Supports({4, true, 25, 30}));
  EXPECT_FALSE(ViewBinariser::Supports({5, true, 24, 30}));
  EXPECT_FALSE(ViewBinariser::Supports({5, true, ViewBinariser::kMaxBoxPx + 2, 30}));
  EXPECT_FALSE(ViewBinariser::Supports({5, true, 25, 256}));
  EXPECT_TRUE(ViewBinariser::Supports({5, false, 200, 128}));  // global: no box
}

}  // namespace
}  // namespace cyclops::perception
