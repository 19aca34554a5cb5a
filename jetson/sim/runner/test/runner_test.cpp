#include "cyclops/sim/runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cyclops/sim/report.hpp"

namespace cyclops::sim {
namespace {

Scenario Short(double duration_s, const std::string& extra = "") {
  const std::string text = R"(
name: short
seed: 5
duration_s: )" + std::to_string(duration_s) +
                           R"(
track: k_track_oval.yaml
start_s_m: 7.0
trucks: [{name: LV, id: 0}, {name: FV1, id: 1}, {name: FV2, id: 2}]
center:
  schedule:
    - {t_s: 0, speed_mps: 0.8, gap_m: 1.2}
)" + extra;
  Result<Scenario> s =
      Scenario::Parse(text, "short.yaml", std::string(CYCLOPS_SOURCE_DIR) + "/config/tracks");
  EXPECT_TRUE(s.ok()) << s.status().message();
  return *s;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Runner, ThreeTrucksPlatoonOnTheOval) {
  const Result<RunRecord> run = RunScenario(Short(20.0));
  ASSERT_TRUE(run.ok()) << run.status().message();
  ASSERT_EQ(run->trucks.size(), 3u);
  for (const TruckMetrics& m : run->trucks) {
    EXPECT_TRUE(m.collisions_s.empty()) << m.name;
    EXPECT_TRUE(m.lane_departures_s.empty()) << m.name;
    EXPECT_LT(m.lateral_error_max_m, 0.1) << m.name;
  }
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_GT(run->trucks[i].min_gap_m, 0.9);
    EXPECT_LT(run->trucks[i].gap_error_rms_m, 0.1);
  }
  // The platoon is at speed at the end, the followers in their places.
  const Sample& lv = run->samples[0].back();
  EXPECT_NEAR(lv.speed_mps, 0.8, 0.05);
  const Sample& fv2 = run->samples[2].back();
  EXPECT_NEAR(fv2.gap_m, 1.2, 0.05);
  EXPECT_EQ(fv2.mode, Mode::kNormal);
  EXPECT_EQ(run->string_stability_ratios.size(), 1u);
}

TEST(Runner, TheScenariosSpeedLimitCapsTheLeaderAndTheFollowers) {
  // A 1.5 m/s target above the paper's V_r^max of 1.4 m/s runs at 1.4; with the limit raised,
  // at 1.5, the followers free to go faster still to hold their gaps.
  Scenario capped = Short(14.0);
  capped.schedule.front().speed_mps = 1.5;
  Scenario raised = capped;
  raised.limits.max_reference_mps = 1.7;
  const Result<RunRecord> at_cap = RunScenario(capped);
  const Result<RunRecord> above = RunScenario(raised);
  ASSERT_TRUE(at_cap.ok()) << at_cap.status().message();
  ASSERT_TRUE(above.ok()) << above.status().message();
  EXPECT_NEAR(at_cap->samples[0].back().speed_mps, 1.4, 0.03);
  EXPECT_NEAR(above->samples[0].back().speed_mps, 1.5, 0.03);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT(at_cap->trucks[i].speed_max_mps, 1.45) << i;
  }
  EXPECT_GT(above->trucks[2].speed_max_mps, 1.5);
  EXPECT_TRUE(above->trucks[2].collisions_s.empty());
}

TEST(Runner, TheSameSeedWritesTheSameCsv) {
  const auto dir = std::filesystem::temp_directory_path() / "cyclops_runner_test";
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b");
  const Scenario sc = Short(6.0, "network: {delay_ms: 5, jitter_ms: 10, loss: 0.1}\n");
  for (const char* sub : {"a", "b"}) {
    const Result<RunRecord> run = RunScenario(sc);
    ASSERT_TRUE(run.ok());
    ASSERT_TRUE(WriteCsv(*run, (dir / sub).string()).ok());
  }
  for (const char* truck : {"LV.csv", "FV1.csv", "FV2.csv"}) {
    const std::string a = ReadAll((dir / "a" / truck).string());
    EXPECT_GT(a.size(), 1000u);
    EXPECT_EQ(a, ReadAll((dir / "b" / truck).string())) << truck;
  }
}

// The simplex supervisor: FV1 follows its predecessor's trailer on the lidar and asks for a
// stop; the leader leads the whole platoon to a stop and every truck stays in its lane.
TEST(Runner, ALaneLossOnAFollowerStopsThePlatoon) {
  const Result<RunRecord> run =
      RunScenario(Short(20.0, "faults: [{kind: lane_loss, truck: FV1, t_s: 8}]\n"));
  ASSERT_TRUE(run.ok());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT(run->samples[i].back().speed_mps, 0.02) << i;
    EXPECT_TRUE(run->trucks[i].collisions_s.empty()) << i;
    EXPECT_TRUE(run->trucks[i].lane_departures_s.empty()) << i;
  }
  EXPECT_EQ(run->samples[0].back().mode, Mode::kSafeStop);
  EXPECT_EQ(run->samples[1].back().mode, Mode::kDegraded);
  EXPECT_EQ(run->samples[2].back().mode, Mode::kSafeStop);
  EXPECT_GT(run->trucks[2].min_gap_m, 0.5);
  ASSERT_FALSE(run->trucks[1].mode_changes.empty());
  const ModeChange& fv1 = run->trucks[1].mode_changes.back();
  EXPECT_NEAR(fv1.t_s, 8.25, 0.05);  // the 250 ms lane timeout
  EXPECT_EQ(fv1.to, Mode::kDegraded);
  EXPECT_NE(fv1.cause & kFaultLaneLost, 0u);
  ASSERT_FALSE(run->trucks[0].mode_changes.empty());
  const ModeChange& lv = run->trucks[0].mode_changes.back();
  EXPECT_EQ(lv.to, Mode::kSafeStop);
  EXPECT_EQ(lv.cause, kFaultPlatoonStop);
  EXPECT_LT(lv.t_s - fv1.t_s, 0.1);  // one V2V delivery and a cycle
}

// The real perception in the loop (short: every frame is rendered and searched): the stacks
// drive on the lane detector's and the lidar tracker's estimates, which match the truth; a
// black camera on FV1 is caught by camera health and stops it.
TEST(Runner, PerceptionOnTheSensorsDrivesThePlatoon) {
  const Result<RunRecord> run =
      RunScenario(Short(3.0,
                        "perception: {mode: sensors}\n"
                        "faults: [{kind: camera_black, truck: FV1, t_s: 2.0}, "
                        "{kind: lidar_noise, truck: FV2, t_s: 0, noise_m: 0.002}]\n"));
  ASSERT_TRUE(run.ok()) << run.status().message();
  for (const TruckMetrics& m : run->trucks) {
    ASSERT_TRUE(m.perception.has_value()) << m.name;
    EXPECT_EQ(m.perception->frames, 91u) << m.name;  // 30 Hz, the first at t = 0
    EXPECT_LT(m.perception->lane_error_rms_m, 0.01) << m.name;
    EXPECT_TRUE(m.lane_departures_s.empty()) << m.name;
  }
  EXPECT_GE(run->trucks[0].perception->lane_valid, 89u);
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_GE(run->trucks[i].perception->trailer_measured, 27u);
    EXPECT_LT(run->trucks[i].perception->gap_error_rms_m, 0.006);
  }
  // Black from 2.0 s: raised after camera health's 0.1 s, then the lane is refused.
  const auto& fv1 = *run->trucks[1].perception;
  ASSERT_EQ(fv1.camera_unhealthy_s.size(), 1u);
  EXPECT_GE(fv1.camera_unhealthy_s[0], 2.1);
  EXPECT_LT(fv1.camera_unhealthy_s[0], 2.1 + 2.0 / 30.0);  // within two frames of it
  EXPECT_LE(fv1.lane_valid, 64u);
  EXPECT_GE(fv1.lane_valid, 58u);
}

TEST(Runner, AJetsonCrashLeavesTheFirmwareToStopTheTruck) {
  const Result<RunRecord> run =
      RunScenario(Short(16.0, "faults: [{kind: jetson_crash, truck: LV, t_s: 8}]\n"));
  ASSERT_TRUE(run.ok());
  // The firmware's watchdog ramps the LV down; the followers see it slow and keep their gaps.
  EXPECT_LT(run->samples[0].back().speed_mps, 0.02);
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_TRUE(run->trucks[i].collisions_s.empty());
    EXPECT_GT(run->trucks[i].min_gap_m, 0.5);
  }
}

// The campaign's mechanics: an onset placed on the lap rather than in time, the run ending a
// set time after it, and the onset's place in the record.
TEST(Runner, AnEstopPlacedOnTheLapStartsThereAndTheRunEndsAfterIt) {
  const Result<RunRecord> run = RunScenario(
      Short(60.0, "end_after_onsets_s: 5\nfaults: [{kind: center_estop, at_s_m: 12}]\n"));
  ASSERT_TRUE(run.ok()) << run.status().message();
  ASSERT_EQ(run->onsets.size(), 1u);
  const FaultOnset& o = run->onsets[0];
  EXPECT_EQ(o.kind, "center_estop");
  EXPECT_NEAR(o.s_m, 12.0, 0.01);
  EXPECT_NEAR(run->sim_time_s, o.t_s + 5.0, 0.002);
  for (const TruckMetrics& m : run->trucks) {
    EXPECT_LT(m.final_speed_mps, 0.05) << m.name;
    EXPECT_LT(m.final_lane_use, 1.0) << m.name;
    EXPECT_TRUE(m.lane_departures_s.empty()) << m.name;
    ASSERT_FALSE(m.mode_changes.empty());
    EXPECT_EQ(m.mode_changes.back().to, Mode::kEmergencyStop) << m.name;
  }
  EXPECT_GT(run->trucks[1].min_gap_fraction, 0.8);
}

TEST(Runner, APlatoonThatDoesNotFitItsRoadIsRefusedWithItsLength) {
  std::string trucks = "trucks: [";
  for (int i = 0; i < 200; ++i) {
    trucks += (i == 0 ? "" : ", ") + std::string("{name: T") + std::to_string(i) +
              ", id: " + std::to_string(i) + "}";
  }
  trucks += "]\n";
  Scenario s = Short(1.0);
  const Result<Scenario> many =
      Scenario::Parse(R"(
name: many
duration_s: 1
track: k_track_oval.yaml
initial_gap_m: 1.0
center: {schedule: [{t_s: 0, speed_mps: 0.5, gap_m: 1.0}]}
)" + trucks,
                      "many.yaml", std::string(CYCLOPS_SOURCE_DIR) + "/config/tracks");
  ASSERT_TRUE(many.ok()) << many.status().message();
  const Result<RunRecord> run = RunScenario(*many);
  ASSERT_FALSE(run.ok());
  const std::string& why = run.status().message();
  EXPECT_NE(why.find("many.yaml: trucks: 200 trucks at a 1.00 m gap are"), std::string::npos)
      << why;
  EXPECT_NE(why.find("do not fit the 48.39 m lap"), std::string::npos) << why;
  PlatoonFit fit;
  EXPECT_FALSE(fit.Check(*many).ok());
  EXPECT_TRUE(fit.Check(s).ok());
}

TEST(Runner, TheSummaryHoldsTheDocumentedKeys) {
  const Result<RunRecord> run = RunScenario(Short(3.0));
  ASSERT_TRUE(run.ok());
  const std::string json = SummaryJson(*run);
  for (const char* key :
       {"\"lateral_error_rms_m\"", "\"lateral_error_max_m\"", "\"gap_error_rms_m\"",
        "\"gap_error_max_m\"", "\"min_gap_m\"", "\"lane_departures\"", "\"collisions\"",
        "\"mode_changes\"", "\"sim_time_s\"", "\"wall_time_s\"", "\"real_time_factor\"", "\"seed\"",
        "\"string_stability_ratios\"", "\"FV2\"", "\"onsets\"", "\"min_gap_fraction\"",
        "\"final_speed_mps\"", "\"final_lane_use\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace cyclops::sim
