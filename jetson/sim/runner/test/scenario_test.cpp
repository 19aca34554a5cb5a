#include "cyclops/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <string>

#include "cyclops/truck/truck_perception.hpp"
#include "cyclops/truck/truck_stack.hpp"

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
  EXPECT_DOUBLE_EQ(s->limits.max_reference_mps, 1.4);  // the paper's V_r^max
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
  EXPECT_NE(ErrorOf(kMinimal + "max_speed_mps: 2.5\n").find("max_speed_mps"), std::string::npos);
}

TEST(Scenario, PicksTheLaneDetector) {
  const Result<Scenario> s =
      Parse(kMinimal + "perception: {mode: sensors, roi: rows, detector: original}\n");
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->perception.detector, "original");
  EXPECT_EQ(s->perception.roi, perception::RoiMode::kRows);
  EXPECT_EQ(Parse(kMinimal)->perception.roi, perception::RoiMode::kWedge);
  // An unknown ROI is refused by its key and its name, not taken for the wedge.
  const std::string unknown = ErrorOf(kMinimal + "perception: {mode: sensors, roi: dynamic}\n");
  EXPECT_NE(unknown.find("perception.roi"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("'dynamic'"), std::string::npos) << unknown;
  EXPECT_EQ(Parse(kMinimal)->perception.detector, "cyclops");
  EXPECT_NE(ErrorOf(kMinimal + "perception: {detector: mine}\n").find("perception.detector"),
            std::string::npos);
  // The original had no wedge.
  EXPECT_NE(ErrorOf(kMinimal + "perception: {detector: original}\n").find("perception.roi"),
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

TEST(Scenario, ReadsObstaclesWithDefaults) {
  EXPECT_TRUE(Parse(kMinimal)->obstacles.empty());
  const Result<Scenario> s = Parse(kMinimal + R"(obstacles:
  - {s_m: 6.5}
  - {s_m: 12, lateral_m: -0.05, length_m: 0.5, width_m: 0.25, height_m: 0.3, t_s: 4,
     duration_s: 2.5}
)");
  ASSERT_TRUE(s.ok()) << s.status().message();
  ASSERT_EQ(s->obstacles.size(), 2u);
  const ObstacleSpec& a = s->obstacles[0];
  EXPECT_DOUBLE_EQ(a.s_m, 6.5);
  EXPECT_DOUBLE_EQ(a.lateral_m, 0.0);
  EXPECT_DOUBLE_EQ(a.length_m, 0.3);
  EXPECT_DOUBLE_EQ(a.width_m, 0.2);
  EXPECT_DOUBLE_EQ(a.height_m, 0.2);
  EXPECT_DOUBLE_EQ(a.t_s, 0.0);
  EXPECT_DOUBLE_EQ(a.duration_s, 0.0);
  const ObstacleSpec& b = s->obstacles[1];
  EXPECT_DOUBLE_EQ(b.s_m, 12.0);
  EXPECT_DOUBLE_EQ(b.lateral_m, -0.05);
  EXPECT_DOUBLE_EQ(b.length_m, 0.5);
  EXPECT_DOUBLE_EQ(b.width_m, 0.25);
  EXPECT_DOUBLE_EQ(b.height_m, 0.3);
  EXPECT_DOUBLE_EQ(b.t_s, 4.0);
  EXPECT_DOUBLE_EQ(b.duration_s, 2.5);
}

TEST(Scenario, RefusesBadObstacles) {
  // Each error names the file and the key (with the obstacle's place in the list) and why.
  auto error_of = [](const std::string& obstacles) {
    return ErrorOf(kMinimal + "obstacles: " + obstacles + "\n");
  };
  const struct {
    const char* obstacles;
    const char* expected;
  } cases[] = {
      {"[{lateral_m: 0.1}]", "s.yaml: obstacles[0].s_m: missing"},
      {"[{s_m: -1}]", "s.yaml: obstacles[0].s_m: -1 is out of range"},
      {"[{s_m: 2}, {s_m: 3, colour: red}]", "s.yaml: obstacles[1].colour: unknown key"},
      {"[{s_m: 2, length_m: 0}]", "s.yaml: obstacles[0].length_m: must be greater than 0"},
      {"[{s_m: 2, width_m: 0}]", "s.yaml: obstacles[0].width_m: must be greater than 0"},
      {"[{s_m: 2, height_m: 0}]", "s.yaml: obstacles[0].height_m: must be greater than 0"},
      {"[{s_m: 2, width_m: -0.2}]", "s.yaml: obstacles[0].width_m: -0.2 is out of range"},
      {"[{s_m: 2, length_m: 50}]", "s.yaml: obstacles[0].length_m: 50 is out of range"},
      {"[{s_m: 2, lateral_m: 20}]", "s.yaml: obstacles[0].lateral_m: 20 is out of range"},
      {"[{s_m: 2, t_s: -1}]", "s.yaml: obstacles[0].t_s: -1 is out of range"},
      {"[{s_m: 2, duration_s: -1}]", "s.yaml: obstacles[0].duration_s: -1 is out of range"},
      {"[{s_m: 2, height_m: tall}]", "s.yaml: obstacles[0].height_m: expected a number"},
      {"{s_m: 2}", "s.yaml: obstacles: expected a list"},
      {"[6.5]", "s.yaml: obstacles[0]: expected a mapping"},
  };
  for (const auto& c : cases) {
    EXPECT_NE(error_of(c.obstacles).find(c.expected), std::string::npos)
        << c.obstacles << " -> " << error_of(c.obstacles);
  }
}

TEST(Scenario, FaultsAndObstaclesMayBePlacedByPosition) {
  const Result<Scenario> s = Parse(kMinimal + R"(end_after_onsets_s: 6
faults:
  - {kind: jetson_crash, truck: FV1, at_s_m: 12.5}
  - {kind: center_estop, at_s_m: 20, t_s: 3, duration_s: 2}
  - {kind: link_loss, truck: LV, t_s: 4}
obstacles:
  - {s_m: 30, appear_at_m: 1.8}
)");
  ASSERT_TRUE(s.ok()) << s.status().message();
  ASSERT_EQ(s->faults.size(), 3u);
  EXPECT_DOUBLE_EQ(*s->faults[0].at_s_m, 12.5);
  EXPECT_DOUBLE_EQ(s->faults[0].t_s, 0.0);  // no earliest time: from the start
  EXPECT_EQ(s->faults[1].kind, FaultKind::kCenterEstop);
  EXPECT_EQ(s->faults[1].truck, "LV");  // the centre's e-stop is placed by the leader
  EXPECT_DOUBLE_EQ(s->faults[1].t_s, 3.0);
  EXPECT_FALSE(s->faults[2].at_s_m.has_value());
  EXPECT_DOUBLE_EQ(*s->obstacles[0].appear_at_m, 1.8);
  EXPECT_DOUBLE_EQ(*s->end_after_onsets_s, 6.0);
  EXPECT_NE(ErrorOf(kMinimal + "faults: [{kind: link_loss, truck: LV}]\n").find("faults[0].t_s"),
            std::string::npos);  // a time or a place
  EXPECT_NE(ErrorOf(kMinimal + "faults: [{kind: center_estop, truck: FV9, t_s: 1}]\n")
                .find("no truck named 'FV9'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(kMinimal + "end_after_onsets_s: 0\n").find("end_after_onsets_s"),
            std::string::npos);
}

TEST(Scenario, TheShippedScenariosLoad) {
  for (const char* name : {"paper_scenario1.yaml", "paper_scenario2.yaml"}) {
    const Result<Scenario> s =
        Scenario::Load(std::string(CYCLOPS_SOURCE_DIR) + "/config/scenarios/" + name);
    ASSERT_TRUE(s.ok()) << s.status().message();
    EXPECT_EQ(s->trucks.size(), 3u);
  }
}

TEST(Scenario, ModuleParamsApplyToEveryTruckThenToOne) {
  const Result<Scenario> s = Parse(R"(
name: t
duration_s: 10
track: tracks/oval.yaml
trucks:
  - {name: LV, id: 0}
  - {name: FV1, id: 1, params: {gap_controller: {kp_per_s: 0.7}}}
center:
  schedule:
    - {t_s: 0, speed_mps: 0.6, gap_m: 1.2}
params:
  gap_controller: {kp_per_s: 0.6, kd: 0.2}
  lidar_tracker: {sector_half_angle_deg: 40}
)");
  ASSERT_TRUE(s.ok()) << s.status().message();
  truck::TruckStackConfig stack;
  truck::TruckPerceptionConfig perception;
  ASSERT_TRUE(s->ApplyParams(0, stack, perception).ok());
  EXPECT_DOUBLE_EQ(stack.gap.kp_per_s, 0.6);
  EXPECT_DOUBLE_EQ(stack.gap.kd, 0.2);
  EXPECT_NEAR(perception.lidar.sector_half_angle_rad, 40.0 * kParamDegToRad, 1e-15);
  stack = {};
  ASSERT_TRUE(s->ApplyParams(1, stack, perception).ok());
  EXPECT_DOUBLE_EQ(stack.gap.kp_per_s, 0.7);
  EXPECT_DOUBLE_EQ(stack.gap.kd, 0.2);
}

TEST(Scenario, BadModuleParamsAreRefusedAtLoadWithTheKey) {
  EXPECT_EQ(ErrorOf(kMinimal + "params: {supervisor: {speed_mismatch_s: 0}}\n"),
            "s.yaml: params.supervisor.speed_mismatch_s: 0 is out of range (0, 60] s");
  EXPECT_EQ(ErrorOf(kMinimal + "params: {lane_keeping: {lookback: 1}}\n"),
            "s.yaml: params.lane_keeping.lookback: unknown key");
}

}  // namespace
}  // namespace cyclops::sim
