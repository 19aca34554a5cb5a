// The shipped scenarios' controllers, run in lock step on the simulator's ground truth (fast,
// so these run under every build's sanitizers), with the simulator's own thresholds: every
// truck in its lane, no collision, the gaps on their references. The same scenarios with the
// real perception in the loop, as shipped, are perception_scenarios_test.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "cyclops/sim/runner.hpp"

namespace cyclops::sim {
namespace {

// `adjust`: a variation on the shipped scenario.
// Runs into `out`; a scenario that does not load or run ends the test (the caller wraps this in
// ASSERT_NO_FATAL_FAILURE) rather than being read anyway.
void RunShipped(const std::string& name, RunRecord& out,
                const std::function<void(Scenario&)>& adjust = nullptr) {
  const Result<Scenario> scenario =
      Scenario::Load(std::string(CYCLOPS_SOURCE_DIR) + "/config/scenarios/" + name);
  ASSERT_TRUE(scenario.ok()) << scenario.status().message();
  Scenario truth = *scenario;
  truth.perception.mode = PerceptionMode::kGroundTruth;
  truth.camera.render = false;
  if (adjust) {
    adjust(truth);
  }
  Result<RunRecord> run = RunScenario(truth);
  ASSERT_TRUE(run.ok()) << run.status().message();
  out = std::move(run).value();
}

void ExpectSafe(const RunRecord& run) {
  for (const TruckMetrics& m : run.trucks) {
    EXPECT_TRUE(m.lane_departures_s.empty()) << m.name;
    EXPECT_TRUE(m.collisions_s.empty()) << m.name;
    EXPECT_LT(m.lateral_error_max_m, 0.06) << m.name;
  }
}

TEST(ShippedScenarios, PaperScenario1KeepsTheGapWhileThePlatoonSpeedsUp) {
  RunRecord run;
  ASSERT_NO_FATAL_FAILURE(RunShipped("paper_scenario1.yaml", run));
  ExpectSafe(run);
  EXPECT_NEAR(run.samples[0].back().speed_mps, 1.2, 0.05);
  for (std::size_t i = 1; i < run.trucks.size(); ++i) {
    EXPECT_LT(run.trucks[i].gap_error_rms_m, 0.03) << run.trucks[i].name;
    EXPECT_GT(run.trucks[i].min_gap_m, 1.0) << run.trucks[i].name;
  }
  ASSERT_EQ(run.string_stability_ratios.size(), 1u);
  EXPECT_LT(run.string_stability_ratios[0], 1.25);
}

TEST(ShippedScenarios, PaperScenario2TracksTheShrinkingGap) {
  RunRecord run;
  ASSERT_NO_FATAL_FAILURE(RunShipped("paper_scenario2.yaml", run));
  ExpectSafe(run);
  for (std::size_t i = 1; i < run.trucks.size(); ++i) {
    EXPECT_NEAR(run.samples[i].back().gap_m, 0.6, 0.03) << run.trucks[i].name;
    EXPECT_LT(run.trucks[i].gap_error_rms_m, 0.05) << run.trucks[i].name;
    EXPECT_GT(run.trucks[i].min_gap_m, 0.55) << run.trucks[i].name;
  }
}

TEST(ShippedScenarios, V2vLossWidensTheGapThenRecovers) {
  RunRecord run;
  ASSERT_NO_FATAL_FAILURE(RunShipped("v2v_loss_fv1.yaml", run));
  ExpectSafe(run);
  const TruckMetrics& fv1 = run.trucks[1];
  ASSERT_GE(fv1.mode_changes.size(), 2u);
  const ModeChange& down = fv1.mode_changes[fv1.mode_changes.size() - 2];
  const ModeChange& up = fv1.mode_changes.back();
  EXPECT_EQ(down.to, Mode::kDegraded);
  EXPECT_NEAR(down.t_s, 15.5, 0.1);  // the 500 ms V2V timeout
  EXPECT_EQ(up.to, Mode::kNormal);
  EXPECT_NEAR(up.t_s, 20.0, 0.1);
  // The gap opens towards the wider sensor-only reference during the loss.
  double widest = 0.0;
  for (const Sample& s : run.samples[1]) {
    if (s.t_s > 15.5 && s.t_s < 20.5) {
      widest = std::max(widest, s.gap_m);
    }
  }
  EXPECT_GT(widest, 0.95);
  EXPECT_NEAR(run.samples[1].back().gap_m, 0.8, 0.03);
  EXPECT_EQ(run.samples[1].back().mode, Mode::kNormal);
}

// A lossy network, never silent for the 500 ms timeout: each follower reports its link lossy
// (DEGRADED, v2v_lossy) within about a second and drives on, on the wider gap; the leader,
// which has no predecessor, is unaffected.
TEST(ShippedScenarios, TwentyPercentV2vLossIsReportedAndDrivenOnAWiderGap) {
  RunRecord run;
  ASSERT_NO_FATAL_FAILURE(RunShipped("v2v_loss_fv1.yaml", run, [](Scenario& s) {
    s.network.loss = 0.2;
    s.faults.clear();
  }));
  ExpectSafe(run);
  EXPECT_EQ(run.trucks[0].mode_changes.size(), 1u);  // booted to NORMAL, and stayed
  EXPECT_EQ(run.samples[0].back().mode, Mode::kNormal);
  for (std::size_t i = 1; i < run.trucks.size(); ++i) {
    const TruckMetrics& m = run.trucks[i];
    ASSERT_EQ(m.mode_changes.size(), 2u) << m.name;  // boot, then degraded for good
    EXPECT_EQ(m.mode_changes[1].to, Mode::kDegraded) << m.name;
    EXPECT_EQ(m.mode_changes[1].cause, kFaultV2vLossy) << m.name;
    EXPECT_LT(m.mode_changes[1].t_s, 2.0) << m.name;
    EXPECT_GT(m.min_gap_m, 0.75) << m.name;
    EXPECT_NEAR(run.samples[i].back().gap_m, 0.8 * 1.5, 0.05) << m.name;
  }
}

// A graceful platoon stop: every truck at standstill in its lane, no collision, gaps well
// clear; the trucks ahead of the faulty one decelerate at the controlled rate, give or take
// the speed loop's lag, and those behind it no harder than it does (a truck its firmware or
// an e-stop stops coasts at neutral, up to 1.5 m/s^2, and whoever follows must keep up).
void ExpectPlatoonStopped(const RunRecord& run, std::size_t faulty) {
  ExpectSafe(run);
  for (std::size_t i = 0; i < run.trucks.size(); ++i) {
    const TruckMetrics& m = run.trucks[i];
    EXPECT_LT(run.samples[i].back().speed_mps, 0.02) << m.name;
    EXPECT_NE(run.samples[i].back().mode, Mode::kNormal) << m.name;
    if (i > 0) {
      EXPECT_GT(m.min_gap_m, 0.2) << m.name;
    }
    if (i < faulty) {
      EXPECT_LT(m.decel_max_mps2, 0.8) << m.name;
    } else if (i > faulty) {
      EXPECT_LT(m.decel_max_mps2, run.trucks[faulty].decel_max_mps2 + 0.05) << m.name;
    }
  }
}

// The first mode change after the platoon is up.
const ModeChange& FirstFault(const TruckMetrics& m) {
  EXPECT_GE(m.mode_changes.size(), 2u) << m.name;
  return m.mode_changes.size() >= 2 ? m.mode_changes[1] : m.mode_changes.front();
}

TEST(ShippedScenarios, ALidarDropoutOnFv2IsAnEmergencyStopAndThePlatoonStops) {
  RunRecord run;
  ASSERT_NO_FATAL_FAILURE(RunShipped("lidar_dropout_fv2.yaml", run));
  ExpectPlatoonStopped(run, 2);
  const ModeChange& fv2 = FirstFault(run.trucks[2]);
  EXPECT_EQ(fv2.to, Mode::kEmergencyStop);
  EXPECT_NE(fv2.cause & kFaultLidarLost, 0u);
  EXPECT_NEAR(fv2.t_s, 20.35, 0.1);  // the 350 ms lidar timeout
  for (std::size_t i = 0; i < 2; ++i) {
    const ModeChange& c = FirstFault(run.trucks[i]);
    EXPECT_EQ(c.to, Mode::kSafeStop) << i;
    EXPECT_EQ(c.cause, kFaultPlatoonStop) << i;
    EXPECT_LT(c.t_s - fv2.t_s, 0.1) << i;
  }
}

class LinkLoss : public ::testing::TestWithParam<const char*> {};

TEST_P(LinkLoss, TheFirmwareStopsTheTruckAndThePlatoonStops) {
  const std::string who = GetParam();
  RunRecord run;
  ASSERT_NO_FATAL_FAILURE(RunShipped("link_loss_" + who + ".yaml", run));
  const std::size_t faulty = who == "lv" ? 0 : who == "fv1" ? 1 : 2;
  ExpectPlatoonStopped(run, faulty);
  const ModeChange& cut = FirstFault(run.trucks[faulty]);
  EXPECT_EQ(cut.to, Mode::kSafeStop);
  EXPECT_NE(cut.cause & kFaultFirmwareLink, 0u);
  for (std::size_t i = 0; i < run.trucks.size(); ++i) {
    if (i != faulty) {
      EXPECT_EQ(FirstFault(run.trucks[i]).cause, kFaultPlatoonStop) << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryTruck, LinkLoss, ::testing::Values("lv", "fv1", "fv2"));

// Seen from 4 m out of the curve, the obstacle only limits the leader's speed: a comfortable
// stop short of it, in NORMAL, and the followers stop on their gaps.
TEST(ShippedScenarios, TheLeaderStopsShortOfAnObstacleItSeesInTime) {
  RunRecord run;
  ASSERT_NO_FATAL_FAILURE(RunShipped("obstacle_lv.yaml", run));
  ExpectSafe(run);
  for (std::size_t i = 0; i < run.trucks.size(); ++i) {
    EXPECT_LT(run.samples[i].back().speed_mps, 0.02) << i;
    EXPECT_EQ(run.trucks[i].mode_changes.size(), 1u) << i;  // boot only
    EXPECT_LT(run.trucks[i].decel_max_mps2, 0.6) << i;
    if (i > 0) {
      EXPECT_GT(run.trucks[i].min_gap_m, 0.8) << i;
    }
  }
}

// Appearing 1.6 m ahead at 1.2 m/s, inside the comfortable stopping distance: the emergency
// brake, and the followers stop hard behind it without touching.
TEST(ShippedScenarios, AnObstacleAppearingCloseIsAnEmergencyStopShortOfIt) {
  RunRecord run;
  ASSERT_NO_FATAL_FAILURE(RunShipped("obstacle_sudden_lv.yaml", run));
  ExpectSafe(run);
  const ModeChange& lv = FirstFault(run.trucks[0]);
  EXPECT_EQ(lv.to, Mode::kEmergencyStop);
  EXPECT_EQ(lv.cause, kFaultObstacle);
  EXPECT_NEAR(lv.t_s, 19.6, 0.15);  // the next scan and cycle
  for (std::size_t i = 0; i < run.trucks.size(); ++i) {
    EXPECT_LT(run.samples[i].back().speed_mps, 0.02) << i;
    if (i > 0) {
      EXPECT_GT(run.trucks[i].min_gap_m, 0.5) << i;
    }
  }
}

}  // namespace
}  // namespace cyclops::sim
