#include "cyclops/sim/fault_schedule.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace cyclops::sim {
namespace {

Scenario TwoTrucks() {
  Scenario s;
  s.trucks = {{"LV", 0}, {"FV1", 1}};
  return s;
}

std::vector<TruckProgress> At(double lv_s_m, double fv1_s_m) {
  return {{lv_s_m, {lv_s_m, 0.0}}, {fv1_s_m, {fv1_s_m, 1.0}}};
}

TEST(FaultSchedule, AFaultPlacedByPositionStartsWhereItsTruckGetsThereAndLastsItsDuration) {
  Scenario s = TwoTrucks();
  FaultSpec crash;
  crash.kind = FaultKind::kJetsonCrash;
  crash.truck = "FV1";
  crash.at_s_m = 10.0;
  crash.duration_s = 2.0;
  s.faults = {crash};
  FaultSchedule schedule(s, 0.3, 48.4, {});
  EXPECT_TRUE(schedule.needs_progress());
  EXPECT_FALSE(schedule.Update(1.0, At(11.0, 9.9)).crashed[1]);  // the leader's place is not it
  EXPECT_FALSE(schedule.all_begun_s().has_value());
  EXPECT_TRUE(schedule.Update(1.5, At(11.6, 10.0)).crashed[1]);
  EXPECT_TRUE(schedule.Update(3.4, At(13.0, 9.0)).crashed[1]);  // started, it runs its time
  EXPECT_FALSE(schedule.Update(3.5, At(13.0, 9.0)).crashed[1]);
  ASSERT_EQ(schedule.onsets().size(), 1u);
  const FaultOnset& o = schedule.onsets()[0];
  EXPECT_EQ(o.kind, "jetson_crash");
  EXPECT_EQ(o.truck, "FV1");
  EXPECT_DOUBLE_EQ(o.t_s, 1.5);
  EXPECT_DOUBLE_EQ(o.s_m, 10.0);
  EXPECT_DOUBLE_EQ(o.y_m, 1.0);
  EXPECT_DOUBLE_EQ(*schedule.all_begun_s(), 1.5);
}

TEST(FaultSchedule, APlaceOnTheSecondLapIsReportedOnTheLap) {
  Scenario s = TwoTrucks();
  FaultSpec stop;
  stop.kind = FaultKind::kCenterEstop;
  stop.truck = "LV";
  stop.at_s_m = 50.0;
  stop.t_s = 2.0;  // and not before
  s.faults = {stop};
  FaultSchedule schedule(s, 0.3, 48.0, {});
  EXPECT_FALSE(schedule.Update(1.0, At(51.0, 45.0)).center_estop);
  EXPECT_TRUE(schedule.Update(2.0, At(52.0, 46.0)).center_estop);
  EXPECT_DOUBLE_EQ(schedule.onsets()[0].s_m, 4.0);
}

TEST(FaultSchedule, ASuddenObstacleAppearsAtItsDistanceFromTheLeadersLidar) {
  Scenario s = TwoTrucks();
  ObstacleSpec box;
  box.s_m = 20.0;
  box.length_m = 0.3;
  box.appear_at_m = 2.0;  // near face at 19.85: the lidar at 17.85, the rear axle at 17.55
  s.obstacles = {box};
  FaultSchedule schedule(s, 0.3, 0.0, {{20.0, -0.175}});
  EXPECT_FALSE(schedule.Update(1.0, At(17.54, 14.0)).obstacle_active[0]);
  EXPECT_TRUE(schedule.Update(1.1, At(17.56, 14.0)).obstacle_active[0]);
  EXPECT_EQ(schedule.onsets()[0].kind, "obstacle");
  EXPECT_DOUBLE_EQ(schedule.onsets()[0].x_m, 20.0);
}

TEST(FaultSchedule, TimedFaultsNeedNoPositions) {
  Scenario s = TwoTrucks();
  FaultSpec noise;
  noise.kind = FaultKind::kLidarNoise;
  noise.truck = "LV";
  noise.t_s = 3.0;
  noise.value = 0.05;
  s.faults = {noise};
  FaultSchedule schedule(s, 0.3, 48.0, {});
  EXPECT_FALSE(schedule.needs_progress());
  EXPECT_EQ(schedule.Update(2.9, At(0, 0)).lidar_noise_m[0], 0.0);
  EXPECT_EQ(schedule.Update(3.0, At(0, 0)).lidar_noise_m[0], 0.05);
}

TEST(ArcLengthUnwrapper, CountsOnPastTheEndOfALap) {
  ArcLengthUnwrapper u(47.0, 48.0);
  EXPECT_DOUBLE_EQ(u.Update(47.5), 47.5);
  EXPECT_DOUBLE_EQ(u.Update(0.5), 48.5);
  EXPECT_DOUBLE_EQ(u.Update(1.0), 49.0);
  ArcLengthUnwrapper behind(-3.0, 48.0);  // a follower starting behind the road's origin
  EXPECT_DOUBLE_EQ(behind.Update(45.5), -2.5);
  EXPECT_DOUBLE_EQ(behind.Update(0.5), 0.5);
}

}  // namespace
}  // namespace cyclops::sim
