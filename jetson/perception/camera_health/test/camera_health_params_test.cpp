#include <gtest/gtest.h>

#include <string>

#include "cyclops/perception/camera_health.hpp"

namespace cyclops::perception {
namespace {

Result<CameraHealthParams> ParseText(const std::string& text) {
  const Result<ConfigNode> node = ConfigNode::Parse(text, "health.yaml");
  if (!node.ok()) {
    return node.status();
  }
  return ParseCameraHealthParams(*node);
}

TEST(CameraHealthParams, EmptyMappingGivesTheDefaults) {
  const Result<CameraHealthParams> p = ParseText("{}");
  ASSERT_TRUE(p.ok()) << p.status().message();
  const CameraHealthParams defaults;
  EXPECT_EQ(p->row_step_px, defaults.row_step_px);
  EXPECT_EQ(p->column_step_px, defaults.column_step_px);
  EXPECT_EQ(p->black_mean_max_dn, defaults.black_mean_max_dn);
  EXPECT_EQ(p->frozen_latency_s, defaults.frozen_latency_s);
  EXPECT_EQ(p->frame_timeout_s, defaults.frame_timeout_s);
}

TEST(CameraHealthParams, ReadsEveryKey) {
  const Result<CameraHealthParams> p = ParseText(
      "row_step_px: 2\ncolumn_step_px: 3\nblack_mean_max_dn: 10\nblack_latency_s: "
      "0.2\nsaturated_level_dn: 240\n"
      "saturated_fraction_min: 0.5\nsaturated_latency_s: 0.3\nlow_contrast_std_max_dn: 3\n"
      "low_contrast_latency_s: 0.5\nfrozen_mad_max_dn: 0.3\nfrozen_min_speed_mps: 0.1\n"
      "frozen_latency_s: 0.4\nframe_timeout_s: 0.15\nrecovery_s: 0.2\n");
  ASSERT_TRUE(p.ok()) << p.status().message();
  EXPECT_EQ(p->row_step_px, 2);
  EXPECT_EQ(p->column_step_px, 3);
  EXPECT_EQ(p->black_mean_max_dn, 10.0);
  EXPECT_EQ(p->black_latency_s, 0.2);
  EXPECT_EQ(p->saturated_level_dn, 240.0);
  EXPECT_EQ(p->saturated_fraction_min, 0.5);
  EXPECT_EQ(p->saturated_latency_s, 0.3);
  EXPECT_EQ(p->low_contrast_std_max_dn, 3.0);
  EXPECT_EQ(p->low_contrast_latency_s, 0.5);
  EXPECT_EQ(p->frozen_mad_max_dn, 0.3);
  EXPECT_EQ(p->frozen_min_speed_mps, 0.1);
  EXPECT_EQ(p->frozen_latency_s, 0.4);
  EXPECT_EQ(p->frame_timeout_s, 0.15);
  EXPECT_EQ(p->recovery_s, 0.2);
}

TEST(CameraHealthParams, ErrorsNameTheKey) {
  for (const auto& [text, key] : std::initializer_list<std::pair<const char*, const char*>>{
           {"row_step_px: 2.5", "row_step_px"},
           {"row_step_px: 0", "row_step_px"},
           {"column_step_px: 65", "column_step_px"},
           {"grid_step_px: 4", "grid_step_px"},
           {"black_latency_s: -1", "black_latency_s"},
           {"saturated_fraction_min: 1.5", "saturated_fraction_min"},
           {"frozen_mad_max_dn: lots", "frozen_mad_max_dn"},
           {"frame_timeout_s: 0", "frame_timeout_s"},
           {"black_mean_max_dn: 200\nsaturated_level_dn: 100", "black_mean_max_dn"},
           {"frozen_latency_ms: 300", "frozen_latency_ms"},
       }) {
    const Result<CameraHealthParams> p = ParseText(text);
    ASSERT_FALSE(p.ok()) << text;
    EXPECT_NE(p.status().message().find(key), std::string::npos) << p.status().message();
    EXPECT_NE(p.status().message().find("health.yaml"), std::string::npos) << p.status().message();
  }
}

}  // namespace
}  // namespace cyclops::perception
