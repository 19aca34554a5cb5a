#include "cyclops/common/camera_config.hpp"

#include <gtest/gtest.h>

#include <string>

namespace cyclops {
namespace {

Result<CameraIntrinsics> ParseText(const std::string& text) {
  const Result<ConfigNode> node = ConfigNode::Parse(text, "camera.yaml");
  if (!node.ok()) {
    return node.status();
  }
  return ParseCameraIntrinsics(*node);
}

TEST(CameraConfig, BrownRoundTripsExactly) {
  CameraIntrinsics in = CameraIntrinsics::OriginalTruck(1);
  in.p1 = 1.25e-4;
  in.p2 = -3.0e-5;
  const std::string text = FormatCameraIntrinsics(in, 0.4321, "calibrated from 17 views\nbrown");
  EXPECT_EQ(text.rfind("# calibrated from 17 views\n# brown\n", 0), 0U) << text;
  const Result<CameraIntrinsics> back = ParseText(text);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->width_px, in.width_px);
  EXPECT_EQ(back->height_px, in.height_px);
  EXPECT_EQ(back->fx_px, in.fx_px);
  EXPECT_EQ(back->fy_px, in.fy_px);
  EXPECT_EQ(back->cx_px, in.cx_px);
  EXPECT_EQ(back->cy_px, in.cy_px);
  EXPECT_EQ(back->model, LensModel::kBrown);
  EXPECT_EQ(back->k, in.k);
  EXPECT_EQ(back->p1, in.p1);
  EXPECT_EQ(back->p2, in.p2);
}

TEST(CameraConfig, KannalaBrandtRoundTripsExactly) {
  CameraIntrinsics in = CameraIntrinsics::WideLens();
  in.k = {-0.0234, -0.0092, 0.0011, -0.00031};
  const std::string text = FormatCameraIntrinsics(in);
  EXPECT_NE(text.find("model: kannala_brandt\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("rms_px"), std::string::npos) << text;
  const Result<CameraIntrinsics> back = ParseText(text);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->model, LensModel::kKannalaBrandt);
  EXPECT_EQ(back->k, in.k);
  EXPECT_EQ(back->fx_px, in.fx_px);
}

TEST(CameraConfig, MissingBrownTermsAreZero) {
  const Result<CameraIntrinsics> in = ParseText(
      "width_px: 640\nheight_px: 480\nfx_px: 330\nfy_px: 331\ncx_px: 320\ncy_px: 240\n"
      "model: brown\nk: [-0.3]\n");
  ASSERT_TRUE(in.ok()) << in.status().message();
  EXPECT_DOUBLE_EQ(in->k[0], -0.3);
  EXPECT_EQ(in->k[1], 0.0);
  EXPECT_EQ(in->p1, 0.0);
}

struct BadCase {
  std::string replace;  // "key: value" replacing that key's line
  std::string expect;   // in the error message
};

class IntrinsicsYamlErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(IntrinsicsYamlErrors, NameTheKey) {
  const std::string base =
      "width_px: 640\nheight_px: 480\nfx_px: 330\nfy_px: 331\ncx_px: 320\ncy_px: 240\n"
      "model: brown\nk: [-0.3, 0.1, -0.02]\np1: 0\np2: 0\n";
  const std::string key = GetParam().replace.substr(0, GetParam().replace.find(':'));
  std::string text;
  bool replaced = false;
  for (std::size_t start = 0; start < base.size();) {
    const std::size_t end = base.find('\n', start);
    const std::string line = base.substr(start, end - start);
    if (line.rfind(key + ":", 0) == 0) {
      text += GetParam().replace + "\n";
      replaced = true;
    } else {
      text += line + "\n";
    }
    start = end + 1;
  }
  if (!replaced) {
    text += GetParam().replace + "\n";
  }
  const Result<CameraIntrinsics> in = ParseText(text);
  ASSERT_FALSE(in.ok()) << text;
  EXPECT_NE(in.status().message().find(GetParam().expect), std::string::npos)
      << in.status().message();
}

INSTANTIATE_TEST_SUITE_P(
    Keys, IntrinsicsYamlErrors,
    ::testing::Values(BadCase{"width_px: 640.5", "width_px"}, BadCase{"height_px: 0", "height_px"},
                      BadCase{"fx_px: -1", "fx_px"}, BadCase{"fy_px: abc", "fy_px"},
                      BadCase{"cx_px: 700", "cx_px"}, BadCase{"model: pinhole", "model"},
                      BadCase{"k: [1, 2, 3, 4]", "k"}, BadCase{"k: [1, x]", "k"},
                      BadCase{"k: 0.1", "k"}, BadCase{"p1: 5", "p1"},
                      BadCase{"fz_px: 3", "fz_px"}));

TEST(CameraConfig, KannalaBrandtRefusesTangentialTerms) {
  const Result<CameraIntrinsics> in = ParseText(
      "width_px: 640\nheight_px: 480\nfx_px: 330\nfy_px: 331\ncx_px: 320\ncy_px: 240\n"
      "model: kannala_brandt\nk: [-0.02, 0.0, 0.0, 0.0]\np2: 0.001\n");
  ASSERT_FALSE(in.ok());
  EXPECT_NE(in.status().message().find("p2"), std::string::npos) << in.status().message();
}

TEST(CameraConfig, MissingKeyIsNamed) {
  const Result<CameraIntrinsics> in = ParseText("width_px: 640\nheight_px: 480\n");
  ASSERT_FALSE(in.ok());
  EXPECT_NE(in.status().message().find("fx_px"), std::string::npos) << in.status().message();
}

}  // namespace
}  // namespace cyclops

namespace cyclops {
namespace {

TEST(CameraConfig, APresetTakesOverrides) {
  const Result<ConfigNode> node =
      ConfigNode::Parse("preset: original_fv2\ncx_px: 321.5\n", "camera.yaml");
  ASSERT_TRUE(node.ok());
  const Result<CameraIntrinsics> in = ParseCameraIntrinsics(*node);
  ASSERT_TRUE(in.ok()) << in.status().message();
  EXPECT_EQ(in->fx_px, CameraIntrinsics::OriginalTruck(2).fx_px);
  EXPECT_EQ(in->k, CameraIntrinsics::OriginalTruck(2).k);
  EXPECT_EQ(in->cx_px, 321.5);
}

TEST(CameraConfig, WithoutAPresetEveryCoreKeyIsRequired) {
  const Result<ConfigNode> node = ConfigNode::Parse(
      "width_px: 640\nheight_px: 480\nfy_px: 330\ncx_px: 320\ncy_px: 240\nmodel: brown\nk: [0]\n",
      "camera.yaml");
  ASSERT_TRUE(node.ok());
  const Result<CameraIntrinsics> in = ParseCameraIntrinsics(*node);
  ASSERT_FALSE(in.ok());
  EXPECT_NE(in.status().message().find("fx_px"), std::string::npos) << in.status().message();
  const Result<ConfigNode> bad = ConfigNode::Parse("preset: gopro\n", "camera.yaml");
  const Result<CameraIntrinsics> refused = ParseCameraIntrinsics(*bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("preset"), std::string::npos);
}

}  // namespace
}  // namespace cyclops
