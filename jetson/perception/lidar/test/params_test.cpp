#include <gtest/gtest.h>

#include <string>

#include "cyclops/perception/lidar_params.hpp"

namespace cyclops::perception {
namespace {

Result<LidarTrackerParams> ParseText(const std::string& text) {
  Result<ConfigNode> node = ConfigNode::Parse(text, "lidar.yaml");
  if (!node.ok()) {
    return node.status();
  }
  return ParseLidarTrackerParams(*node);
}

TEST(LidarTrackerParams, DefaultsAreValid) {
  EXPECT_TRUE(Validate(LidarTrackerParams{}).ok());
}

TEST(LidarTrackerParams, ParsesKeysWithUnits) {
  const Result<LidarTrackerParams> p = ParseText(
      "mount_yaw_deg: 180\nsector_half_angle_deg: 45\nmin_group_points: 4\n"
      "lane_gate: false\ntrack_timeout_s: 0.5\nextend_free_ends: false\n");
  ASSERT_TRUE(p.ok()) << p.status().message();
  EXPECT_NEAR(p->mount_yaw_rad, 3.14159265358979, 1e-12);
  EXPECT_NEAR(p->sector_half_angle_rad, 45.0 * kDegToRad, 1e-12);
  EXPECT_EQ(p->min_group_points, 4);
  EXPECT_FALSE(p->lane_gate);
  EXPECT_FALSE(p->extend_free_ends);
  EXPECT_DOUBLE_EQ(p->track_timeout_s, 0.5);
  EXPECT_EQ(p->birth_hits, LidarTrackerParams{}.birth_hits);  // untouched default
}

TEST(LidarTrackerParams, TheMountIsTheTrucksGeometryNotATrackerParameter) {
  const Result<LidarTrackerParams> p = ParseText("mount_x_m: 0.12\n");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("mount_x_m"), std::string::npos) << p.status().message();
}

TEST(LidarTrackerParams, BadValuesAreRefusedNamingTheKey) {
  struct Case {
    const char* yaml;
    const char* key;
  };
  for (const Case c : {
           Case{"sector_half_angle_deg: 200\n", "sector_half_angle_deg"},
           Case{"sector_half_angle_deg: 0\n", "sector_half_angle_deg"},
           Case{"min_group_points: 2.5\n", "min_group_points"},
           Case{"min_group_points: 1\n", "min_group_points"},
           Case{"track_timeout_s: -1\n", "track_timeout_s"},
           Case{"lane_half_width_m: abc\n", "lane_half_width_m"},
           Case{"lane_gate: maybe\n", "lane_gate"},
           Case{"min_gap_m: 2.0\nmax_gap_m: 1.0\n", "max_gap_m"},
           Case{"split_distance: 0.04\n", "split_distance"},  // unit missing: unknown key
       }) {
    const Result<LidarTrackerParams> p = ParseText(c.yaml);
    ASSERT_FALSE(p.ok()) << c.yaml;
    EXPECT_NE(p.status().message().find(c.key), std::string::npos) << p.status().message();
    EXPECT_NE(p.status().message().find("lidar.yaml"), std::string::npos) << p.status().message();
  }
}

TEST(LidarTrackerParams, ValidateNamesTheField) {
  LidarTrackerParams p;
  p.association_gate_m = 0.0;
  Status s = Validate(p);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("association_gate_m"), std::string::npos);
  p = {};
  p.max_gap_m = p.min_gap_m;
  s = Validate(p);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("max_gap_m"), std::string::npos);
}

}  // namespace
}  // namespace cyclops::perception
