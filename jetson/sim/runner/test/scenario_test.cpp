#include "cyclops/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <string>

namespace cyclops::sim {
namespace {

const std::string kMinimal = R"(
name: t
duration_s: 10
track: tracks/oval.yaml
trucks: [{name: LV, id: 0}, {name: FV1, id: 1}]
center:
  schedule:
    - {t_s: 0, speed_mps: 0.6, gap_m: 1.2}
)";

Result<Scenario> Parse(const std::string& text) {
  return Scenario::Parse(text, "s.yaml", "/cfg");
}

// The error for `text`, which must not load.
std::string ErrorOf(const std::string& text) {
  const Result<Scenario> s = Parse(text);
  EXPECT_FALSE(s.ok());
  return s.status().message();
}

TEST(Scenario, ReadsAMinimalScenarioWithDefaults) {
  const Result<Scenario> s = Parse(kMinimal);
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->track_file, "/cfg/tracks/oval.yaml");
  EXPECT_EQ(s->lane, "outer");
  EXPECT_EQ(s->trucks.size(), 2u);
  EXPECT_EQ(s->seed, 1u);
  EXPECT_DOUBLE_EQ(s->network.delay_s, 0.005);
  EXPECT_TRUE(s->write_csv);
}

TEST(Scenario, RampsInterpolateAndLaterStepsTakeOverMidRamp) {
  const Result<Scenario> s = Parse(R"(
name: t
duration_s: 60
track: oval.yaml
trucks: [{name: LV, id: 0}]
center:
  schedule:
    - {t_s: 0, speed_mps: 0.6, gap_m: 1.2}
    - {t_s: 10, speed_mps: 1.2, ramp_s: 10}
    - {t_s: 15, gap_m: 0.6}
    - {t_s: 30, speed_mps: 0.0, ramp_s: 4}
    - {t_s: 40, emergency_stop: true}
    - {t_s: 45, clear_emergency_stop: true}
)");
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_DOUBLE_EQ(s->TargetsAt(5.0).speed_mps, 0.6);
  EXPECT_DOUBLE_EQ(s->TargetsAt(12.5).speed_mps, 0.75);
  EXPECT_DOUBLE_EQ(s->TargetsAt(12.5).gap_m, 1.2);
  EXPECT_DOUBLE_EQ(s->TargetsAt(17.5).speed_mps, 1.05);  // the gap step does not stop the ramp
  EXPECT_DOUBLE_EQ(s->TargetsAt(17.5).gap_m, 0.6);
  EXPECT_DOUBLE_EQ(s->TargetsAt(32.0).speed_mps, 0.6);
  EXPECT_FALSE(s->TargetsAt(39.0).emergency_stop);
  EXPECT_TRUE(s->TargetsAt(41.0).emergency_stop);
  EXPECT_FALSE(s->TargetsAt(46.0).emergency_stop);
}

TEST(Scenario, ErrorsNameTheFileTheKeyAndTheReason) {
  std::string text = kMinimal + "spead: 3\n";
  EXPECT_NE(ErrorOf(text).find("spead"), std::string::npos);
  EXPECT_NE(ErrorOf(text).find("s.yaml"), std::string::npos);

  text = kMinimal;
  text.replace(text.find("duration_s: 10"), 14, "duration_s: -1");
  EXPECT_NE(ErrorOf(text).find("duration_s"), std::string::npos);

  EXPECT_NE(ErrorOf(kMinimal + "faults: [{kind: meteor, truck: LV, t_s: 1}]\n").find("meteor"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kMinimal + "faults: [{kind: v2v_loss, truck: FV9, t_s: 1}]\n").find("FV9"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kMinimal + "faults: [{kind: camera_freeze, truck: FV1, t_s: 1}]\n")
                .find("perception: {mode: sensors}"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kMinimal + "faults: [{kind: v2v_delay, truck: FV1, t_s: 1}]\n").find("delay_s"),
            std::string::npos);
}

TEST(Scenario, RefusesInconsistentTrucksAndSchedules) {
  std::string text = kMinimal;
  text.replace(text.find("{name: FV1, id: 1}"), 18, "{name: LV, id: 1}");
  EXPECT_NE(ErrorOf(text).find("two trucks are named"), std::string::npos);

  text = kMinimal;
  text.replace(text.find("{name: LV, id: 0}"), 17, "{name: LV, id: 3}");
  EXPECT_NE(ErrorOf(text).find("id 0"), std::string::npos);

  EXPECT_NE(ErrorOf(kMinimal + "    - {t_s: 0, speed_mps: 1.0}\n").find("increasing"),
            std::string::npos);
  text = kMinimal;
  text.replace(text.find("speed_mps: 0.6, "), 16, "");
  EXPECT_NE(ErrorOf(text).find("both speed_mps and gap_m"), std::string::npos);
}

TEST(Scenario, TheShippedScenariosLoad) {
  for (const char* name : {"paper_scenario1.yaml", "paper_scenario2.yaml"}) {
    const Result<Scenario> s =
        Scenario::Load(std::string(CYCLOPS_SOURCE_DIR) + "/config/scenarios/" + name);
    ASSERT_TRUE(s.ok()) << s.status().message();
    EXPECT_EQ(s->trucks.size(), 3u);
  }
}

}  // namespace
}  // namespace cyclops::sim
