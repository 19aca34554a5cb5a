// The shipped scenarios' controllers, run in lock step on the simulator's ground truth (fast,
// so these run under every build's sanitizers), with the simulator's own thresholds: every
// truck in its lane, no collision, the gaps on their references. The same scenarios with the
// real perception in the loop, as shipped, are perception_scenarios_test.
#include <gtest/gtest.h>

#include <string>

#include "cyclops/sim/runner.hpp"

namespace cyclops::sim {
namespace {

RunRecord RunShipped(const std::string& name) {
  const Result<Scenario> scenario =
      Scenario::Load(std::string(CYCLOPS_SOURCE_DIR) + "/config/scenarios/" + name);
  EXPECT_TRUE(scenario.ok()) << scenario.status().message();
  Scenario truth = *scenario;
  truth.perception.mode = PerceptionMode::kGroundTruth;
  truth.camera.render = false;
  Result<RunRecord> run = RunScenario(truth);
  EXPECT_TRUE(run.ok()) << run.status().message();
  return std::move(run).value();
}

void ExpectSafe(const RunRecord& run) {
  for (const TruckMetrics& m : run.trucks) {
    EXPECT_TRUE(m.lane_departures_s.empty()) << m.name;
    EXPECT_TRUE(m.collisions_s.empty()) << m.name;
    EXPECT_LT(m.lateral_error_max_m, 0.06) << m.name;
  }
}

TEST(ShippedScenarios, PaperScenario1KeepsTheGapWhileThePlatoonSpeedsUp) {
  const RunRecord run = RunShipped("paper_scenario1.yaml");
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
  const RunRecord run = RunShipped("paper_scenario2.yaml");
  ExpectSafe(run);
  for (std::size_t i = 1; i < run.trucks.size(); ++i) {
    EXPECT_NEAR(run.samples[i].back().gap_m, 0.6, 0.03) << run.trucks[i].name;
    EXPECT_LT(run.trucks[i].gap_error_rms_m, 0.05) << run.trucks[i].name;
    EXPECT_GT(run.trucks[i].min_gap_m, 0.55) << run.trucks[i].name;
  }
}

TEST(ShippedScenarios, V2vLossWidensTheGapThenRecovers) {
  const RunRecord run = RunShipped("v2v_loss_fv1.yaml");
  ExpectSafe(run);
  const TruckMetrics& fv1 = run.trucks[1];
  ASSERT_GE(fv1.mode_changes.size(), 2u);
  const ModeChange& down = fv1.mode_changes[fv1.mode_changes.size() - 2];
  const ModeChange& up = fv1.mode_changes.back();
  EXPECT_EQ(down.to, truck::Mode::kDegraded);
  EXPECT_NEAR(down.t_s, 15.5, 0.1);  // the 500 ms V2V timeout
  EXPECT_EQ(up.to, truck::Mode::kNormal);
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
  EXPECT_EQ(run.samples[1].back().mode, truck::Mode::kNormal);
}

}  // namespace
}  // namespace cyclops::sim
