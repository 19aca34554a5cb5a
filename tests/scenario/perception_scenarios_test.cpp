// The shipped scenarios as shipped: every truck's real perception (lane detector with the
// dynamic ROI, lidar tracker, camera health) on rendered frames and simulated scans, in the
// loop with the real truck stacks and firmware. Optimised builds only (a minute of simulated
// driving renders thousands of frames); each test is its own ctest entry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cyclops/sim/runner.hpp"

namespace cyclops::sim {
namespace {

// Runs a shipped scenario into `out`; a scenario that does not load or run ends the test
// (the caller wraps this in ASSERT_NO_FATAL_FAILURE) rather than being read anyway.
void RunShipped(const std::string& name, RunRecord& out) {
  const Result<Scenario> scenario =
      Scenario::Load(std::string(CYCLOPS_SOURCE_DIR) + "/config/scenarios/" + name);
  ASSERT_TRUE(scenario.ok()) << scenario.status().message();
  EXPECT_EQ(scenario->perception.mode, PerceptionMode::kSensors) << name;
  Result<RunRecord> run = RunScenario(*scenario);
  ASSERT_TRUE(run.ok()) << run.status().message();
  out = std::move(run).value();
}

void Print(const RunRecord& run) {
  for (const TruckMetrics& m : run.trucks) {
    const auto& p = *m.perception;
    std::printf(
        "%s: lateral rms %.2f cm max %.2f cm, gap error rms %.2f cm, min gap %.3f m; lane "
        "%llu/%llu frames, preview error %.2f mm rms, heading %.3f deg rms; trailer %llu/%llu "
        "scans, gap %.2f mm rms\n",
        m.name.c_str(), m.lateral_error_rms_m * 100, m.lateral_error_max_m * 100,
        m.gap_error_rms_m * 100, m.min_gap_m, static_cast<unsigned long long>(p.lane_valid),
        static_cast<unsigned long long>(p.frames), p.lane_error_rms_m * 1e3,
        p.heading_error_rms_rad * 57.29577951308232,
        static_cast<unsigned long long>(p.trailer_measured),
        static_cast<unsigned long long>(p.scans), p.gap_error_rms_m * 1e3);
  }
  std::printf("real-time factor %.2f\n", run.real_time_factor());
}

// What the truck says of its offset from the lane centre at the rear axle (its state's
// lane_offset_m, the dashboard's and the viewers' lateral error) is the offset the world has:
// known nearly always, within a centimetre or two, in the curves as on the straights. (The
// lane-keeping law's error, which the state once carried under that name, is 14 cm off in the
// K-Track's curves.)
void ExpectLaneOffsetEstimated(const std::string& name, const std::vector<Sample>& samples) {
  double sq[2] = {0.0, 0.0};
  std::size_t n[2] = {0, 0};
  std::size_t unknown = 0;
  for (const Sample& s : samples) {
    if (std::isnan(s.lane_offset_estimate_m)) {
      ++unknown;
      continue;
    }
    const int curve = s.in_curve ? 1 : 0;
    sq[curve] += std::pow(s.lane_offset_estimate_m - s.lateral_error_m, 2);
    ++n[curve];
  }
  EXPECT_LE(unknown, samples.size() / 50) << name << ": lane offset unknown too often";
  for (int curve = 0; curve < 2; ++curve) {
    if (n[curve] == 0) {
      continue;
    }
    const double rms_m = std::sqrt(sq[curve] / static_cast<double>(n[curve]));
    std::printf("%s: lane offset estimate vs truth %.2f cm rms on %s (%zu samples)\n", name.c_str(),
                rms_m * 100, curve ? "curves" : "straights", n[curve]);
    EXPECT_LT(rms_m, 0.015) << name << (curve ? " in curves" : " on straights");
  }
}

// Every truck in its lane and clear of the others, its perception valid and accurate (the
// lidar's gap to within `gap_rms_m`).
void ExpectHealthyPerception(const RunRecord& run, double gap_rms_m = 0.005) {
  for (std::size_t i = 0; i < run.trucks.size(); ++i) {
    const TruckMetrics& m = run.trucks[i];
    ASSERT_TRUE(m.perception.has_value());
    const auto& p = *m.perception;
    EXPECT_TRUE(m.lane_departures_s.empty()) << m.name;
    EXPECT_TRUE(m.collisions_s.empty()) << m.name;
    EXPECT_LT(m.lateral_error_max_m, 0.06) << m.name;
    ExpectLaneOffsetEstimated(run.trucks[i].name, run.samples[i]);
    EXPECT_GE(p.lane_valid, p.frames * 99 / 100) << m.name;
    EXPECT_LT(p.lane_error_rms_m, 0.01) << m.name;
    EXPECT_LT(p.heading_error_rms_rad, 0.0175) << m.name;
    EXPECT_TRUE(p.camera_unhealthy_s.empty()) << m.name;
    EXPECT_EQ(p.scans_rejected, 0u) << m.name;
    if (i > 0) {
      EXPECT_GE(p.trailer_measured, p.scans * 95 / 100) << m.name;
      EXPECT_LT(p.gap_error_rms_m, gap_rms_m) << m.name;
    }
  }
}

TEST(PerceptionScenarios, PaperScenario1) {
  RunRecord run;
  ASSERT_NO_FATAL_FAILURE(RunShipped("paper_scenario1.yaml", run));
  Print(run);
  ExpectHealthyPerception(run);
  EXPECT_NEAR(run.samples[0].back().speed_mps, 1.2, 0.05);
  for (std::size_t i = 1; i < run.trucks.size(); ++i) {
    EXPECT_LT(run.trucks[i].gap_error_rms_m, 0.03) << run.trucks[i].name;
    EXPECT_GT(run.trucks[i].min_gap_m, 1.0) << run.trucks[i].name;
  }
  // String stability: FV2's peak gap error in the leader's speed changes no larger than FV1's,
  // within 5%.
  ASSERT_EQ(run.string_stability_ratios.size(), 1u);
  std::printf("string stability FV2/FV1 %.3f (whole run %.3f)\n", run.string_stability_ratios[0],
              run.peak_gap_error_ratios[0]);
  EXPECT_LE(run.string_stability_ratios[0], 1.05);
}

TEST(PerceptionScenarios, PaperScenario2) {
  RunRecord run;
  ASSERT_NO_FATAL_FAILURE(RunShipped("paper_scenario2.yaml", run));
  Print(run);
  ExpectHealthyPerception(run);
  for (std::size_t i = 1; i < run.trucks.size(); ++i) {
    EXPECT_NEAR(run.samples[i].back().gap_m, 0.6, 0.03) << run.trucks[i].name;
    EXPECT_GT(run.trucks[i].min_gap_m, 0.55) << run.trucks[i].name;
  }
}

TEST(PerceptionScenarios, DynamicRoiAtAShortGap) {
  RunRecord run;
  ASSERT_NO_FATAL_FAILURE(RunShipped("roi_wedge_0p6.yaml", run));
  Print(run);
  ExpectHealthyPerception(run);
}

// Camera health catches the frozen camera; the supervisor hands FV1's steering to the trailer
// follower and asks for a stop, and the leader stops the whole platoon, every truck in its
// lane. Unchecked, the frozen frame steers FV1 straight on into the curve and out of its lane
// (the stack's lidar then loses the trailer and stops it; the paper's trucks had neither).
TEST(PerceptionScenarios, CameraFreezeOnFv1) {
  RunRecord mitigated;
  ASSERT_NO_FATAL_FAILURE(RunShipped("camera_freeze_fv1.yaml", mitigated));
  Print(mitigated);
  const TruckMetrics& fv1 = mitigated.trucks[1];
  ASSERT_EQ(fv1.perception->camera_unhealthy_s.size(), 1u);
  const double latency_s = fv1.perception->camera_unhealthy_s[0] - 32.0;
  std::printf("frozen camera detected after %.3f s\n", latency_s);
  EXPECT_GT(latency_s, 0.25);
  EXPECT_LT(latency_s, 0.45);
  for (std::size_t i = 0; i < mitigated.trucks.size(); ++i) {
    const TruckMetrics& m = mitigated.trucks[i];
    EXPECT_TRUE(m.lane_departures_s.empty()) << m.name;
    EXPECT_TRUE(m.collisions_s.empty()) << m.name;
    EXPECT_LT(mitigated.samples[i].back().speed_mps, 0.01) << m.name;
    EXPECT_NE(mitigated.samples[i].back().mode, Mode::kNormal) << m.name;
    EXPECT_LT(m.decel_max_mps2, 0.8) << m.name;  // the controlled stop's 0.5, and lag
    if (i > 0) {
      EXPECT_GT(m.min_gap_m, 0.2) << m.name;
    }
  }
  EXPECT_LT(fv1.lateral_error_max_m, 0.04);
  // FV1 on the trailer follower; the leader stops the platoon within a V2V delivery.
  ASSERT_EQ(fv1.mode_changes.size(), 2u);
  EXPECT_EQ(fv1.mode_changes[1].to, Mode::kDegraded);
  EXPECT_NE(fv1.mode_changes[1].cause & kFaultCameraUnhealthy, 0u);
  const TruckMetrics& lv = mitigated.trucks[0];
  ASSERT_EQ(lv.mode_changes.size(), 2u);
  EXPECT_EQ(lv.mode_changes[1].to, Mode::kSafeStop);
  EXPECT_EQ(lv.mode_changes[1].cause, kFaultPlatoonStop);
  EXPECT_LT(lv.mode_changes[1].t_s - fv1.mode_changes[1].t_s, 0.1);
  // Stopped, it stays stopped: the frozen camera is not forgotten at standstill.
  EXPECT_LT(fv1.mode_changes.back().t_s, 33.0);

  RunRecord unmitigated;
  ASSERT_NO_FATAL_FAILURE(RunShipped("camera_freeze_fv1_unmitigated.yaml", unmitigated));
  Print(unmitigated);
  const TruckMetrics& blind = unmitigated.trucks[1];
  std::printf("unmitigated: FV1 up to %.1f cm off its lane centre, preview error %.1f cm rms\n",
              blind.lateral_error_max_m * 100, blind.perception->lane_error_rms_m * 100);
  EXPECT_GT(blind.lateral_error_max_m, 0.08);
  EXPECT_GT(blind.perception->lane_error_rms_m, 0.05);
  EXPECT_FALSE(blind.lane_departures_s.empty());  // a wheel over the lane's edge
}

// V2V lost for 5 s while the platoon speeds up: FV1, and FV2 which no longer hears it, hold a
// gap widened to 1.8 m on their own lidars through the curve, and close it again. The lidar
// tracker must keep the trailer 0.4 m off the follower's path, its side showing, the truck
// beyond it in view: before it could, FV2 lost its trailer and the platoon stopped.
TEST(PerceptionScenarios, V2vLossOnFv1) {
  RunRecord run;
  ASSERT_NO_FATAL_FAILURE(RunShipped("v2v_loss_fv1_sensors.yaml", run));
  Print(run);
  ExpectHealthyPerception(run, 0.008);  // the widened gap, 1.8 m, seen obliquely in the curve
  const TruckMetrics& lv = run.trucks[0];
  EXPECT_EQ(lv.mode_changes.size(), 1u) << "the leader was asked to stop";
  for (std::size_t i = 1; i < run.trucks.size(); ++i) {
    const TruckMetrics& m = run.trucks[i];
    ASSERT_EQ(m.mode_changes.size(), 3u) << m.name;
    EXPECT_EQ(m.mode_changes[1].to, Mode::kDegraded) << m.name;
    EXPECT_NE(m.mode_changes[1].cause & kFaultPredecessorLost, 0u) << m.name;
    EXPECT_NEAR(m.mode_changes[1].t_s, 20.5, 0.3) << m.name;
    EXPECT_EQ(m.mode_changes[2].to, Mode::kNormal) << m.name;
    EXPECT_NEAR(m.mode_changes[2].t_s, 25.1, 0.3) << m.name;
    double widest_reference_m = 0.0;
    double widest_gap_m = 0.0;
    for (const Sample& s : run.samples[i]) {
      widest_reference_m = std::max(widest_reference_m, s.gap_ref_m);
      widest_gap_m = std::max(widest_gap_m, s.gap_m);
    }
    EXPECT_NEAR(widest_reference_m, 1.8, 1e-6) << m.name;
    EXPECT_GT(widest_gap_m, 1.55) << m.name;
    EXPECT_NEAR(run.samples[i].back().gap_m, 1.2, 0.06) << m.name;  // closed again
  }
}

}  // namespace
}  // namespace cyclops::sim
