#include "cyclops/common/param_spec.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace cyclops {
namespace {

struct Offset {
  double x_m = 0.0;
};

struct Sample {
  double gain = 0.5;
  double angle_rad = 30.0 * kParamDegToRad;
  Offset mount;
  int points = 5;
  std::size_t window = 64;
  bool enabled = true;
  std::chrono::milliseconds period{20};
  double low_m = 0.1;
  double high_m = 0.2;
};

std::optional<ParamError> Relations(const Sample& s) {
  if (s.high_m < s.low_m) {
    return ParamError{"high_m", "must be at least low_m"};
  }
  return std::nullopt;
}

const ParamSpec<Sample> kRows[] = {
    {"gain", [](Sample& s) -> double& { return s.gain; }, "", 0.0, 1.0, "a gain", 1.0,
     ParamBounds::kOpenMin},
    {"angle_deg", [](Sample& s) -> double& { return s.angle_rad; }, "deg", 0.0, 180.0, "an angle",
     kParamDegToRad, ParamBounds::kOpenMin},
    {"mount_x_m", [](Sample& s) -> double& { return s.mount.x_m; }, "m", -1.0, 1.0, "nested"},
    {"points", [](Sample& s) -> int& { return s.points; }, "", 2.0, 100.0, "a count"},
    {"window", [](Sample& s) -> std::size_t& { return s.window; }, "", 1.0, 1000.0, "size"},
    {"enabled", [](Sample& s) -> bool& { return s.enabled; }, "", 0.0, 0.0, "a switch"},
    {"period_ms", [](Sample& s) -> std::chrono::milliseconds& { return s.period; }, "ms", 1.0,
     1000.0, "a period", 1e-3},
    {"low_m", [](Sample& s) -> double& { return s.low_m; }, "m", 0.0, 1.0, "lower"},
    {"high_m", [](Sample& s) -> double& { return s.high_m; }, "m", 0.0, 1.0, "upper"},
};
const ParamTable<Sample> kTable{"sample", kRows, Relations};

Result<Sample> ParseText(const std::string& text) {
  Result<ConfigNode> node = ConfigNode::Parse(text, "p.yaml");
  if (!node.ok()) {
    return node.status();
  }
  return ParseParams(*node, kTable, Sample{});
}

TEST(ParamSpec, MissingKeysKeepTheDefaults) {
  const Result<Sample> s = ParseText("{}");
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->gain, 0.5);
  EXPECT_EQ(s->angle_rad, 30.0 * kParamDegToRad);
  EXPECT_EQ(s->period, std::chrono::milliseconds(20));
}

TEST(ParamSpec, ReadsEveryKindWithItsScale) {
  const Result<Sample> s = ParseText(
      "gain: 0.25\nangle_deg: 90\nmount_x_m: -0.3\npoints: 7\nwindow: 10\nenabled: false\n"
      "period_ms: 50\n");
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->gain, 0.25);
  EXPECT_EQ(s->angle_rad, 90.0 * kParamDegToRad);
  EXPECT_EQ(s->mount.x_m, -0.3);
  EXPECT_EQ(s->points, 7);
  EXPECT_EQ(s->window, 10U);
  EXPECT_FALSE(s->enabled);
  EXPECT_EQ(s->period, std::chrono::milliseconds(50));
}

TEST(ParamSpec, RefusesNamingFileKeyAndReason) {
  struct Case {
    const char* yaml;
    const char* message;
  };
  for (const Case c : {
           Case{"gain: 0\n", "p.yaml: gain: 0 is out of range (0, 1]"},
           Case{"angle_deg: 181\n", "p.yaml: angle_deg: 181 is out of range (0, 180] deg"},
           Case{"points: 2.5\n", "p.yaml: points: 2.5 is not a whole number"},
           Case{"points: x\n", "p.yaml: points: expected a number"},
           Case{"enabled: maybe\n", "p.yaml: enabled: expected true or false"},
           Case{"low_m: 0.5\nhigh_m: 0.4\n", "p.yaml: high_m: must be at least low_m"},
           Case{"gian: 0.3\n", "p.yaml: gian: unknown key"},
       }) {
    const Result<Sample> s = ParseText(c.yaml);
    ASSERT_FALSE(s.ok()) << c.yaml;
    EXPECT_EQ(s.status().message(), c.message);
  }
}

TEST(ParamSpec, ValidateUsesTheSameRanges) {
  EXPECT_TRUE(ValidateParams(Sample{}, kTable).ok());
  Sample s;
  s.angle_rad = 0.0;
  EXPECT_EQ(ValidateParams(s, kTable).message(),
            "sample.angle_deg: 0 is out of range (0, 180] deg");
  s = {};
  s.window = 0;
  EXPECT_EQ(ValidateParams(s, kTable).message(), "sample.window: 0 is out of range [1, 1000]");
  s = {};
  s.high_m = 0.05;
  EXPECT_EQ(ValidateParams(s, kTable).message(), "sample.high_m: must be at least low_m");
}

TEST(ParamSpec, YamlOfTheValuesReadsBackTheSame) {
  Sample s;
  s.gain = 0.1 + 0.2;  // not the shortest decimal's double
  s.mount.x_m = 0.12;
  std::ostringstream yaml;
  WriteParamsYaml(yaml, kTable, s, 2);
  EXPECT_NE(yaml.str().find("  angle_deg: 30  # deg\n"), std::string::npos) << yaml.str();
  EXPECT_NE(yaml.str().find("  enabled: true\n"), std::string::npos) << yaml.str();
  EXPECT_NE(yaml.str().find("  period_ms: 20  # ms\n"), std::string::npos) << yaml.str();
  const Result<Sample> back = ParseText(yaml.str());
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->gain, s.gain);
  EXPECT_EQ(back->angle_rad, s.angle_rad);
  EXPECT_EQ(back->mount.x_m, s.mount.x_m);
}

TEST(ParamSpec, MarkdownListsEveryRowWithItsDefault) {
  std::ostringstream md;
  WriteParamsMarkdown(md, kTable);
  EXPECT_NE(md.str().find("| `angle_deg` | deg | 30 | > 0 | 180 | an angle |"), std::string::npos)
      << md.str();
  EXPECT_NE(md.str().find("| `points` |  | 5 | 2 | 100 | a count |"), std::string::npos)
      << md.str();
}

}  // namespace
}  // namespace cyclops
