#include "cyclops/control/longitudinal/emergency_braking.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>

namespace cyclops::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Stop(double v, double a) {
  return EmergencyBraking::StopDistance(v, a, 0.2, 0.25);
}
double Stoppable(double d, double a) {
  return EmergencyBraking::StoppableSpeed(d, a, 0.2, 0.25);
}
// The slow-down curve: 0.4 m/s² toward the standoff plus the 0.1 m stop margin.
double ComfortStop(double v) {
  return EmergencyBraking::StopDistance(v, 0.4, 0.2, 0.35);
}
double Comfort(double d) {
  return EmergencyBraking::StoppableSpeed(d, 0.4, 0.2, 0.35);
}

TEST(EmergencyBraking, StopDistanceIsDeadTimePlusBrakingPlusStandoff) {
  EXPECT_NEAR(Stop(1.2, 1.0), 0.24 + 0.72 + 0.25, 1e-12);
  EXPECT_NEAR(Stop(1.2, 0.4), 0.24 + 1.8 + 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(Stop(0.0, 1.0), 0.25);
  EXPECT_EQ(Stop(1.0, 0.0), kInf);
}

TEST(EmergencyBraking, StoppableSpeedInvertsTheStopDistance) {
  for (const double a : {0.4, 1.0, 3.0}) {
    for (double v = 0.01; v < 2.0; v += 0.07) {
      EXPECT_NEAR(Stoppable(Stop(v, a), a), v, 1e-12) << "v " << v << " a " << a;
    }
  }
  EXPECT_EQ(Stoppable(0.25, 1.0), 0.0);
  EXPECT_EQ(Stoppable(0.1, 1.0), 0.0);
  EXPECT_EQ(Stoppable(2.0, 0.0), 0.0);
  // Without dead time it is the familiar sqrt(2·a·d).
  EXPECT_NEAR(EmergencyBraking::StoppableSpeed(2.25, 0.5, 0.0, 0.25), std::sqrt(2.0), 1e-12);
}

TEST(EmergencyBraking, NoObstacleSetsNoLimit) {
  EmergencyBraking eb;
  const BrakingDecision out = eb.Assess(std::nullopt, 1.2);
  EXPECT_EQ(out.speed_limit_mps, kInf);
  EXPECT_FALSE(out.brake);
  EXPECT_NEAR(out.stop_distance_m, Stop(1.2, 1.0), 1e-12);
  EXPECT_NEAR(out.slow_down_distance_m, Stop(1.2, 0.4) + 0.1, 1e-12);
}

TEST(EmergencyBraking, AFarObstacleSetsNoLimit) {
  EmergencyBraking eb;
  // Beyond the comfort stopping distance of the 1.5 m/s top speed (3.46 m).
  for (const double d : {3.5, 6.0, 12.0}) {
    const BrakingDecision out = eb.Assess(d, 1.2);
    EXPECT_EQ(out.speed_limit_mps, kInf) << d;
    EXPECT_FALSE(out.brake);
  }
}

TEST(EmergencyBraking, TheLimitStartsAboveTheTopSpeedSoItNeverJumps) {
  EmergencyBraking eb;
  const double zone_m = ComfortStop(1.5);
  EXPECT_EQ(eb.Assess(zone_m + 1e-6, 0.5).speed_limit_mps, kInf);
  EXPECT_NEAR(eb.Assess(zone_m - 1e-6, 0.5).speed_limit_mps, 1.5, 1e-5);
  // A slow truck is not limited below its speed until its own slow-down zone.
  const BrakingDecision out = eb.Assess(2.0, 0.5);
  EXPECT_GT(out.speed_limit_mps, 0.5);
  EXPECT_LT(out.speed_limit_mps, 1.5);
}

TEST(EmergencyBraking, InTheSlowDownZoneTheLimitFallsAsTheObstacleNears) {
  EmergencyBraking eb;
  const double v = 1.0;  // slow-down zone 1.80 m, emergency below 1.075 m
  double previous = v;
  for (const double d : {1.75, 1.5, 1.35, 1.2, 1.1}) {
    const BrakingDecision out = eb.Assess(d, v);
    EXPECT_FALSE(out.brake) << d;
    EXPECT_LT(out.speed_limit_mps, previous) << d;
    EXPECT_NEAR(out.speed_limit_mps, Comfort(d), 1e-12);
    previous = out.speed_limit_mps;
  }
}

TEST(EmergencyBraking, InsideTheBrakingDistanceItBrakes) {
  EmergencyBraking eb;
  const BrakingDecision out = eb.Assess(1.2, 1.2);  // needs 1.21 m at full braking
  EXPECT_TRUE(out.brake);
  EXPECT_EQ(out.speed_limit_mps, 0.0);
}

TEST(EmergencyBraking, ItBrakesWithAMarginBeforeTheLastMoment) {
  // At 1.2 m/s: 1.21 m at full braking, 1.39 m at the 80 % the test allows.
  EmergencyBraking eb;
  EXPECT_TRUE(eb.Assess(1.35, 1.2).brake);
  EmergencyBraking later;
  EXPECT_FALSE(later.Assess(1.42, 1.2).brake);
}

TEST(EmergencyBraking, InsideTheStandoffItBrakesEvenStanding) {
  EmergencyBraking eb;
  EXPECT_TRUE(eb.Assess(0.2, 0.0).brake);
}

TEST(EmergencyBraking, AnOrdinaryStopAlongTheLimitNeverBrakes) {
  // Exactly on the slow-down curve, down to where it stops.
  EmergencyBraking eb;
  for (double v = 1.5; v > 1e-3; v *= 0.9) {
    EXPECT_FALSE(eb.Assess(ComfortStop(v), v).brake) << v;
  }
  EXPECT_FALSE(eb.Assess(0.35, 0.0).brake);
  EXPECT_EQ(eb.Assess(0.35, 0.0).speed_limit_mps, 0.0);
}

TEST(EmergencyBraking, TheBrakeHoldsUntilStandstillAndAClearPath) {
  EmergencyBraking eb;
  ASSERT_TRUE(eb.Assess(1.2, 1.2).brake);
  // Still moving: neither a vanished nor a receding obstacle lets go.
  EXPECT_TRUE(eb.Assess(std::nullopt, 0.8).brake);
  EXPECT_TRUE(eb.Assess(5.0, 0.3).brake);
  EXPECT_EQ(eb.Assess(5.0, 0.3).speed_limit_mps, 0.0);
  // Stopped, with the obstacle closer than the slow-down distance of the 1.2 m/s the brake
  // fired at (2.39 m): it holds, however the distance jitters.
  for (int k = 0; k < 20; ++k) {
    EXPECT_TRUE(eb.Assess(1.0 + ((k % 2) != 0 ? 0.3 : -0.3), 0.0).brake) << k;
  }
  EXPECT_TRUE(eb.Assess(2.3, 0.0).brake);
  // Gone beyond it: the brake lets go and the limit takes over, low near the obstacle.
  const BrakingDecision out = eb.Assess(2.5, 0.0);
  EXPECT_FALSE(out.brake);
  EXPECT_NEAR(out.speed_limit_mps, Comfort(2.5), 1e-12);
}

TEST(EmergencyBraking, AtStandstillAClearPathReleasesTheBrake) {
  EmergencyBraking eb;
  ASSERT_TRUE(eb.Assess(0.9, 1.0).brake);
  EXPECT_TRUE(eb.Assess(std::nullopt, 0.5).brake);
  const BrakingDecision out = eb.Assess(std::nullopt, 0.01);
  EXPECT_FALSE(out.brake);
  EXPECT_EQ(out.speed_limit_mps, kInf);
}

TEST(EmergencyBraking, AStopInsideTheStandoffHoldsUntilTheObstacleMovesAway) {
  EmergencyBraking eb;
  ASSERT_TRUE(eb.Assess(0.24, 0.03).brake);
  EXPECT_TRUE(eb.Assess(0.30, 0.0).brake);  // short of where an ordinary stop ends
  EXPECT_FALSE(eb.Assess(0.36, 0.0).brake);
}

TEST(EmergencyBraking, ResetClearsALatchedBrake) {
  EmergencyBraking eb;
  ASSERT_TRUE(eb.Assess(1.0, 1.2).brake);
  eb.Reset();
  EXPECT_FALSE(eb.braking());
  EXPECT_FALSE(eb.Assess(std::nullopt, 1.2).brake);
}

struct Approach {
  double final_gap_m = 0.0;
  double final_speed_mps = 0.0;
  double peak_decel_mps2 = 0.0;
  bool braked = false;
};

// The leader at 1.2 m/s toward a static obstacle that its lidar first sees `seen_at_m` ahead.
// The truck: 0.15 s of command dead time (with the 50 ms cycle, within the 0.2 s latency), a
// first-order speed loop (0.15 s) on min(cruise, limit) whose deceleration the drive train
// caps at brake_decel, and full braking while `brake` is set.
Approach Drive(double seen_at_m) {
  const EmergencyBrakingParams params;
  EmergencyBraking eb(params);
  constexpr double kDt = 0.005;
  constexpr int kStepsPerCycle = 10;
  constexpr std::size_t kDelaySteps = 30;
  constexpr double kTau = 0.15;
  constexpr double kCruise = 1.2;
  struct Command {
    double speed_mps;
    bool brake;
  };
  std::array<Command, kDelaySteps> delay{};
  delay.fill({kCruise, false});
  Command issued{kCruise, false};
  double v = kCruise;
  double gap = seen_at_m;
  Approach run;
  for (int k = 0; k < 6000; ++k) {
    if (k % kStepsPerCycle == 0) {
      const BrakingDecision d = eb.Assess(gap, v);
      issued = {std::min(kCruise, d.speed_limit_mps), d.brake};
      run.braked = run.braked || d.brake;
    }
    const Command applied = delay[static_cast<std::size_t>(k) % kDelaySteps];
    delay[static_cast<std::size_t>(k) % kDelaySteps] = issued;
    double accel = applied.brake ? -params.brake_decel_mps2 : (applied.speed_mps - v) / kTau;
    accel = std::clamp(accel, -params.brake_decel_mps2, 0.5);
    const double v_next = std::max(v + accel * kDt, 0.0);
    run.peak_decel_mps2 = std::max(run.peak_decel_mps2, (v - v_next) / kDt);
    gap -= 0.5 * (v + v_next) * kDt;
    v = v_next;
  }
  run.final_gap_m = gap;
  run.final_speed_mps = v;
  return run;
}

TEST(EmergencyBraking, ClosedLoopAnObstacleSeenEarlyIsAnOrdinaryStop) {
  const Approach run = Drive(4.0);
  EXPECT_LT(run.final_speed_mps, 1e-3);
  EXPECT_FALSE(run.braked);
  // Between the standoff and the slow-down curve's end, 10 cm beyond it.
  EXPECT_GE(run.final_gap_m, 0.25);
  EXPECT_LE(run.final_gap_m, 0.35);
  EXPECT_LT(run.peak_decel_mps2, 1.0);
}

TEST(EmergencyBraking, ClosedLoopAnObstacleSeenLateStillStopsAtTheStandoff) {
  for (const double seen_at_m : {2.0, 1.6, 1.4, 1.3, 1.2}) {
    const Approach run = Drive(seen_at_m);
    EXPECT_LT(run.final_speed_mps, 1e-3) << seen_at_m;
    EXPECT_GE(run.final_gap_m, 0.25) << seen_at_m;
    EXPECT_LE(run.peak_decel_mps2, 1.0 + 1e-9) << seen_at_m;
  }
  // From 1.6 m the limit alone stops it, at the drive train's full deceleration; from 1.4 m
  // (1.39 m at 80 % of full braking) it is the emergency.
  EXPECT_FALSE(Drive(1.6).braked);
  EXPECT_TRUE(Drive(1.4).braked);
}

TEST(EmergencyBraking, ClosedLoopTooLateForTheStandoffItStillStopsShortOfTheObstacle) {
  // 1.21 m needed to keep the standoff; the 0.15 s of the model's dead time and 0.72 m of full
  // braking take 0.9 m.
  const Approach run = Drive(1.0);
  EXPECT_TRUE(run.braked);
  EXPECT_EQ(run.final_speed_mps, 0.0);
  EXPECT_LT(run.final_gap_m, 0.25);
  EXPECT_GT(run.final_gap_m, 0.0);
}

}  // namespace
}  // namespace cyclops::control
