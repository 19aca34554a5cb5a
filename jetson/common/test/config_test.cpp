#include "cyclops/common/config.hpp"

#include <gtest/gtest.h>

namespace cyclops {
namespace {

ConfigNode Parse(const std::string& text) {
  auto node = ConfigNode::Parse(text, "test.yaml");
  EXPECT_TRUE(node.ok()) << node.status().message();
  return *node;
}

TEST(Config, ReadsNumbersStringsAndLists) {
  ConfigReader r(Parse("name: oval\nlength_m: 7.7\nlanes:\n  - {id: a}\n  - {id: b}\n"));
  EXPECT_EQ(r.String("name"), "oval");
  EXPECT_DOUBLE_EQ(r.Number("length_m", 0.0, 10.0), 7.7);
  const auto lanes = r.Sequence("lanes", true);
  ASSERT_EQ(lanes.size(), 2u);
  ConfigReader lane(lanes[1]);
  EXPECT_EQ(lane.String("id"), "b");
  EXPECT_TRUE(lane.Finish().ok());
  EXPECT_TRUE(r.Finish().ok());
}

TEST(Config, NamesTheFileTheKeyAndTheReason) {
  ConfigReader r(Parse("roads:\n  - {length_m: -3}\n"));
  ConfigReader road(r.Sequence("roads", true)[0]);
  road.Number("length_m", 0.0, 100.0);
  EXPECT_EQ(road.Finish().message(), "test.yaml: roads[0].length_m: -3 is out of range [0, 100]");
}

TEST(Config, RefusesUnknownKeys) {
  ConfigReader r(Parse("length_m: 1\nlenght_m: 2\n"));
  r.Number("length_m", 0.0, 10.0);
  EXPECT_EQ(r.Finish().message(), "test.yaml: lenght_m: unknown key");
}

TEST(Config, ReportsMissingKeysAndWrongTypes) {
  ConfigReader missing(Parse("a: 1\n"));
  missing.Number("b", 0.0, 1.0);
  EXPECT_EQ(missing.Finish().message(), "test.yaml: b: missing");
  ConfigReader wrong(Parse("a: [1, 2]\n"));
  wrong.Number("a", 0.0, 1.0);
  EXPECT_EQ(wrong.Finish().message(), "test.yaml: a: expected a number");
  ConfigReader not_finite(Parse("a: .nan\n"));
  not_finite.Number("a", 0.0, 1.0);
  EXPECT_EQ(not_finite.Finish().message(), "test.yaml: a: expected a number");
}

TEST(Config, ReportsSyntaxErrorsWithTheLine) {
  const auto node = ConfigNode::Parse("a: 1\nb: [1, 2\n", "broken.yaml");
  ASSERT_FALSE(node.ok());
  EXPECT_EQ(node.status().message().rfind("broken.yaml:", 0), 0u);
}

TEST(Config, AMissingFileIsNotFound) {
  const auto node = ConfigNode::Load("/nonexistent/x.yaml");
  ASSERT_FALSE(node.ok());
  EXPECT_EQ(node.status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace cyclops
