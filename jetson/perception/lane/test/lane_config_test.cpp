#include <gtest/gtest.h>

#include "cyclops/perception/birds_eye.hpp"
#include "cyclops/perception/lane_detector.hpp"

namespace cyclops::perception {
namespace {

Result<BirdsEyeCalibration> ParseText(const std::string& text) {
  auto root = ConfigNode::Parse(text, "cal.yaml");
  EXPECT_TRUE(root.ok());
  return ParseBirdsEyeCalibration(*root);
}

TEST(LaneConfig, ReadsAMountCalibration) {
  const auto c = ParseText(R"(
camera: {preset: original_fv1}
mount: {forward_m: 0.34, height_m: 0.26, pitch_down_deg: 14}
view: {near_m: 0.56, far_m: 1.54, half_width_m: 0.385, px_per_m: 250}
)");
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->kind, BirdsEyeCalibration::Kind::kMount);
  EXPECT_NEAR(c->intrinsics.fx_px, 325.4567, 1e-3);
  EXPECT_NEAR(c->pose.pitch_down_rad, 14.0 * 3.14159265358979 / 180.0, 1e-9);
  EXPECT_EQ(c->width_px(), 193);
  EXPECT_EQ(c->height_px(), 245);
}

TEST(LaneConfig, NamesTheKeyOfABadValue) {
  const auto unknown = ParseText(R"(
camera: {preset: wide_lens}
mount: {forward_m: 0.34, height_m: 0.26, pich_down_deg: 14}
view: {near_m: 0.56, far_m: 1.54, half_width_m: 0.385, px_per_m: 250}
)");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("cal.yaml"), std::string::npos);
  EXPECT_NE(unknown.status().message().find("pich_down_deg"), std::string::npos);

  const auto quad = ParseText(R"(
camera: {preset: wide_lens}
homography: {image_px: [[1, 2], [3, 4], [5, 6]], floor_m: [[1, 1], [1, -1], [2, -1], [2, 1]]}
view: {near_m: 0.56, far_m: 1.54, half_width_m: 0.385, px_per_m: 250}
)");
  ASSERT_FALSE(quad.ok());
  EXPECT_NE(quad.status().message().find("image_px"), std::string::npos);

  const auto lens = ParseText(R"(
camera: {width_px: 640, height_px: 480, fx_px: 330, fy_px: 330, cx_px: 320, cy_px: 240, model: fisheye, k: [0]}
mount: {height_m: 0.26}
view: {near_m: 0.56, far_m: 1.54, half_width_m: 0.385, px_per_m: 250}
)");
  ASSERT_FALSE(lens.ok());
  EXPECT_NE(lens.status().message().find("model"), std::string::npos);
}

TEST(LaneConfig, NamesEveryRoiModeAndRefusesOthers) {
  for (const RoiMode mode : {RoiMode::kStatic, RoiMode::kRows, RoiMode::kWedge}) {
    const Result<RoiMode> parsed = ParseRoiMode(ToString(mode));
    ASSERT_TRUE(parsed.ok()) << parsed.status().message();
    EXPECT_EQ(*parsed, mode);
  }
  const Result<RoiMode> unknown = ParseRoiMode("Wedge");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().message(), "'Wedge' is not static, rows or wedge");
}

TEST(LaneConfig, ReadsDetectorParameters) {
  auto node = ConfigNode::Parse(
      "{lane_width_m: 3.7, roi_mode: rows, binarisation: global, colour_weights_bgr: [-0.5, 0.75, "
      "0.75]}",
      "lane.yaml");
  ASSERT_TRUE(node.ok());
  const auto p = ParseLaneDetectorParams(*node);
  ASSERT_TRUE(p.ok()) << p.status().message();
  EXPECT_EQ(p->lane_width_m, 3.7);
  EXPECT_EQ(p->roi_mode, RoiMode::kRows);
  EXPECT_EQ(p->binarisation, Binarisation::kGlobal);
  EXPECT_EQ(p->colour_weights_bgr[0], -0.5);

  auto bad = ConfigNode::Parse("{roi_mode: dynamic}", "lane.yaml");
  const auto refused = ParseLaneDetectorParams(*bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("roi_mode"), std::string::npos);
  auto even = ConfigNode::Parse("{blur_kernel_px: 4}", "lane.yaml");
  EXPECT_FALSE(ParseLaneDetectorParams(*even).ok());
}

}  // namespace
}  // namespace cyclops::perception
