#include "cyclops/control/supervisor/supervisor.hpp"

#include <gtest/gtest.h>

namespace cyclops::control {
namespace {

constexpr double kDt = 1.0 / 30.0;

// A follower with every input there, driving at 0.8 m/s.
SupervisorInputs HealthyFollower(double speed_mps = 0.8) {
  SupervisorInputs in;
  in.leader = false;
  in.camera_healthy = true;
  in.lane_fresh = true;
  in.lidar_fresh = true;
  in.trailer_fresh = true;
  in.predecessor_fresh = true;
  in.link_connected = true;
  in.speed_mps = speed_mps;
  in.commanded_mps = speed_mps;
  return in;
}

SupervisorInputs HealthyLeader(double speed_mps = 0.8) {
  SupervisorInputs in = HealthyFollower(speed_mps);
  in.leader = true;
  in.trailer_fresh = false;
  in.predecessor_fresh = false;
  in.center_fresh = true;
  return in;
}

// Boots (at standstill, everything there) and returns the supervisor in NORMAL.
Supervisor Booted(const SupervisorInputs& healthy) {
  Supervisor s;
  SupervisorInputs standing = healthy;
  standing.speed_mps = standing.commanded_mps = 0.0;
  const SupervisorDecision d = s.Step(standing, 0.0, kDt);
  EXPECT_EQ(d.mode, Mode::kNormal) << FaultNames(d.faults);
  return s;
}

TEST(Supervisor, BootsStoppedUntilEveryInputIsThere) {
  Supervisor s;
  SupervisorInputs in = HealthyFollower(0.0);
  in.predecessor_fresh = false;
  SupervisorDecision d = s.Step(in, 0.0, kDt);
  EXPECT_EQ(d.mode, Mode::kSafeStop);
  EXPECT_EQ(d.stop, StopKind::kControlled);
  in.predecessor_fresh = true;
  d = s.Step(in, 0.1, kDt);
  EXPECT_EQ(d.mode, Mode::kNormal);
  ASSERT_TRUE(d.transition.has_value());
  EXPECT_EQ(d.transition->from, Mode::kSafeStop);
  EXPECT_EQ(d.transition->to, Mode::kNormal);
  EXPECT_TRUE(d.feed_forward);
  EXPECT_EQ(d.lateral, LateralSource::kLaneKeeping);
  EXPECT_FALSE(d.request_platoon_stop);
}

TEST(Supervisor, CameraLostOnAFollowerFollowsTheTrailerToAStopAndAsksThePlatoonToStop) {
  Supervisor s = Booted(HealthyFollower());
  SupervisorInputs in = HealthyFollower();
  in.camera_healthy = false;
  SupervisorDecision d = s.Step(in, 1.0, kDt);
  EXPECT_EQ(d.mode, Mode::kDegraded);
  EXPECT_EQ(d.lateral, LateralSource::kTrailerFollow);
  EXPECT_EQ(d.stop, StopKind::kControlled);
  EXPECT_GT(d.stop_decel_mps2, 0.0);
  EXPECT_TRUE(d.request_platoon_stop);
  EXPECT_NE(d.cause & kFaultCameraUnhealthy, 0u);
  ASSERT_TRUE(d.transition.has_value());
  EXPECT_EQ(d.transition->to, Mode::kDegraded);

  // At standstill the camera is still bad: it stays stopped and keeps asking.
  in.speed_mps = in.commanded_mps = 0.0;
  d = s.Step(in, 5.0, kDt);
  EXPECT_EQ(d.mode, Mode::kDegraded);
  EXPECT_TRUE(d.request_platoon_stop);
  // The camera recovers at standstill: back to normal.
  in.camera_healthy = true;
  d = s.Step(in, 6.0, kDt);
  EXPECT_EQ(d.mode, Mode::kNormal);
  EXPECT_FALSE(d.request_platoon_stop);
}

TEST(Supervisor, ACameraThatRecoversWhileMovingDoesNotEndTheStop) {
  Supervisor s = Booted(HealthyFollower());
  SupervisorInputs in = HealthyFollower();
  in.lane_fresh = false;
  EXPECT_EQ(s.Step(in, 1.0, kDt).mode, Mode::kDegraded);
  in.lane_fresh = true;
  const SupervisorDecision d = s.Step(in, 1.1, kDt);
  EXPECT_EQ(d.mode, Mode::kDegraded);
  EXPECT_EQ(d.lateral, LateralSource::kLaneKeeping);  // the better controller steers again
  EXPECT_EQ(d.stop, StopKind::kControlled);
}

TEST(Supervisor, CameraAndLidarLostTogetherIsAnEmergency) {
  Supervisor s = Booted(HealthyFollower());
  SupervisorInputs in = HealthyFollower();
  in.camera_healthy = false;
  in.trailer_fresh = false;
  in.lidar_fresh = false;
  const SupervisorDecision d = s.Step(in, 1.0, kDt);
  EXPECT_EQ(d.mode, Mode::kEmergencyStop);
  EXPECT_EQ(d.stop, StopKind::kEmergency);
  EXPECT_EQ(d.lateral, LateralSource::kLastPath);
  EXPECT_NE(d.cause & kFaultTrailerLost, 0u);
  EXPECT_TRUE(d.request_platoon_stop);
}

TEST(Supervisor, AFollowerMovingWithoutAGapStopsHardThenWaitsForTheTrailer) {
  Supervisor s = Booted(HealthyFollower());
  SupervisorInputs in = HealthyFollower();
  in.lidar_fresh = false;
  in.trailer_fresh = false;
  SupervisorDecision d = s.Step(in, 1.0, kDt);
  EXPECT_EQ(d.mode, Mode::kEmergencyStop);
  EXPECT_EQ(d.lateral, LateralSource::kLaneKeeping);
  in.speed_mps = in.commanded_mps = 0.0;
  d = s.Step(in, 3.0, kDt);
  EXPECT_EQ(d.mode, Mode::kSafeStop);  // stopped, the e-stop is released, the stop is not
  in.lidar_fresh = in.trailer_fresh = true;
  d = s.Step(in, 4.0, kDt);
  EXPECT_EQ(d.mode, Mode::kNormal);
}

TEST(Supervisor, V2vLossRunsSensorOnlyOnAWiderGapWithoutStopping) {
  Supervisor s = Booted(HealthyFollower());
  SupervisorInputs in = HealthyFollower();
  in.predecessor_fresh = false;
  SupervisorDecision d = s.Step(in, 1.0, kDt);
  EXPECT_EQ(d.mode, Mode::kDegraded);
  EXPECT_EQ(d.stop, StopKind::kNone);
  EXPECT_FALSE(d.feed_forward);
  EXPECT_GT(d.gap_factor, 1.0);
  EXPECT_EQ(d.lateral, LateralSource::kLaneKeeping);
  EXPECT_FALSE(d.request_platoon_stop);
  in.predecessor_fresh = true;
  d = s.Step(in, 6.0, kDt);
  EXPECT_EQ(d.mode, Mode::kNormal);
  EXPECT_TRUE(d.feed_forward);
  EXPECT_DOUBLE_EQ(d.gap_factor, 1.0);
}

TEST(Supervisor, ALossyV2vLinkDegradesOnAWiderGapKeepingTheFeedForward) {
  Supervisor s = Booted(HealthyFollower());
  SupervisorInputs in = HealthyFollower();
  in.predecessor_lossy = true;
  SupervisorDecision d = s.Step(in, 1.0, kDt);
  EXPECT_EQ(d.mode, Mode::kDegraded);
  EXPECT_EQ(d.cause, kFaultV2vLossy);
  EXPECT_EQ(d.faults & kFaultPredecessorLost, 0u);
  EXPECT_EQ(d.stop, StopKind::kNone);
  EXPECT_TRUE(d.feed_forward);  // what does arrive is fresh
  EXPECT_DOUBLE_EQ(d.gap_factor, s.params().sensor_only_gap_factor);
  EXPECT_FALSE(d.request_platoon_stop);
  ASSERT_TRUE(d.transition.has_value());
  EXPECT_EQ(d.transition->cause, kFaultV2vLossy);

  // Silent now: lost, and a lost link is not also called lossy.
  in.predecessor_fresh = false;
  d = s.Step(in, 2.0, kDt);
  EXPECT_EQ(d.mode, Mode::kDegraded);
  EXPECT_EQ(d.cause, kFaultPredecessorLost);
  EXPECT_FALSE(d.feed_forward);
  EXPECT_DOUBLE_EQ(d.gap_factor, s.params().sensor_only_gap_factor);

  in.predecessor_fresh = true;
  in.predecessor_lossy = false;
  d = s.Step(in, 3.0, kDt);
  EXPECT_EQ(d.mode, Mode::kNormal);
  EXPECT_DOUBLE_EQ(d.gap_factor, 1.0);
}

TEST(Supervisor, TheLeaderHasNoPredecessorLinkToJudge) {
  Supervisor s = Booted(HealthyLeader());
  SupervisorInputs in = HealthyLeader();
  in.predecessor_lossy = true;
  const SupervisorDecision d = s.Step(in, 1.0, kDt);
  EXPECT_EQ(d.mode, Mode::kNormal);
  EXPECT_EQ(d.faults, kFaultNone);
}

TEST(Supervisor, AnotherTrucksRequestStopsThisOneWithoutRelayingIt) {
  Supervisor s = Booted(HealthyLeader());
  SupervisorInputs in = HealthyLeader();
  in.platoon_stop_requested = true;
  SupervisorDecision d = s.Step(in, 1.0, kDt);
  EXPECT_EQ(d.mode, Mode::kSafeStop);
  EXPECT_EQ(d.cause, kFaultPlatoonStop);
  EXPECT_FALSE(d.request_platoon_stop);
  // The request ends while it is still moving: the stop is finished first.
  in.platoon_stop_requested = false;
  EXPECT_EQ(s.Step(in, 2.0, kDt).mode, Mode::kSafeStop);
  in.speed_mps = in.commanded_mps = 0.0;
  EXPECT_EQ(s.Step(in, 4.0, kDt).mode, Mode::kNormal);
}

// Two trucks boot at different times, each without its firmware link at first: each asks the
// platoon to stop and hears the other ask. Once its own cause has gone, a standing truck asks no
// more, so both come up once both are whole instead of holding each other stopped for good.
TEST(Supervisor, StandingTrucksDoNotHoldEachOtherStoppedWithOldRequests) {
  Supervisor a;
  Supervisor b;
  SupervisorInputs in_a = HealthyLeader(0.0);
  SupervisorInputs in_b = HealthyFollower(0.0);
  in_a.link_connected = false;
  in_b.link_connected = false;
  SupervisorDecision da = a.Step(in_a, 0.0, kDt);
  SupervisorDecision db = b.Step(in_b, 0.0, kDt);
  EXPECT_TRUE(da.request_platoon_stop);
  EXPECT_TRUE(db.request_platoon_stop);
  in_a.link_connected = in_b.link_connected = true;
  for (int k = 1; k <= 5; ++k) {
    in_a.platoon_stop_requested = db.request_platoon_stop;
    in_b.platoon_stop_requested = da.request_platoon_stop;
    da = a.Step(in_a, k * kDt, kDt);
    db = b.Step(in_b, k * kDt, kDt);
  }
  EXPECT_FALSE(da.request_platoon_stop);
  EXPECT_FALSE(db.request_platoon_stop);
  EXPECT_EQ(da.mode, Mode::kNormal) << FaultNames(da.cause);
  EXPECT_EQ(db.mode, Mode::kNormal) << FaultNames(db.cause);
}

// While it still moves, a truck stopping for a cause of its own keeps asking until it stands,
// even if the cause clears on the way (the others may have missed a sample).
TEST(Supervisor, AMovingTruckAsksUntilItStands) {
  Supervisor s = Booted(HealthyLeader());
  SupervisorInputs in = HealthyLeader();
  in.lidar_fresh = false;
  EXPECT_TRUE(s.Step(in, 1.0, kDt).request_platoon_stop);
  in.lidar_fresh = true;
  EXPECT_TRUE(s.Step(in, 1.1, kDt).request_platoon_stop);
  in.speed_mps = in.commanded_mps = 0.0;
  const SupervisorDecision d = s.Step(in, 3.0, kDt);
  EXPECT_FALSE(d.request_platoon_stop);
  EXPECT_EQ(d.mode, Mode::kNormal);
}

TEST(Supervisor, TheLeaderStopsForItsOwnFaultsAndAsksThePlatoonToo) {
  for (const auto& [name, breaker] :
       std::initializer_list<std::pair<const char*, void (*)(SupervisorInputs&)>>{
           {"link", [](SupervisorInputs& in) { in.link_connected = false; }},
           {"centre", [](SupervisorInputs& in) { in.center_fresh = false; }},
           {"lidar", [](SupervisorInputs& in) { in.lidar_fresh = false; }},
       }) {
    Supervisor s = Booted(HealthyLeader());
    SupervisorInputs in = HealthyLeader();
    breaker(in);
    const SupervisorDecision d = s.Step(in, 1.0, kDt);
    EXPECT_EQ(d.mode, Mode::kSafeStop) << name;
    EXPECT_TRUE(d.request_platoon_stop) << name;
  }
}

// A truck with nothing to steer by but the lane it last saw (1.3 m of it) stops as short as it
// can; standing, a lost camera is an ordinary stop.
TEST(Supervisor, ALeaderThatGoesBlindWhileMovingStopsHardOnItsLastPath) {
  for (const auto& [name, breaker] :
       std::initializer_list<std::pair<const char*, void (*)(SupervisorInputs&)>>{
           {"camera", [](SupervisorInputs& in) { in.camera_healthy = false; }},
           {"lane", [](SupervisorInputs& in) { in.lane_fresh = false; }},
       }) {
    Supervisor s = Booted(HealthyLeader());
    SupervisorInputs in = HealthyLeader();
    breaker(in);
    SupervisorDecision d = s.Step(in, 1.0, kDt);
    EXPECT_EQ(d.mode, Mode::kEmergencyStop) << name;
    EXPECT_EQ(d.stop, StopKind::kEmergency) << name;
    EXPECT_EQ(d.lateral, LateralSource::kLastPath) << name;
    EXPECT_TRUE(d.request_platoon_stop) << name;
    in.speed_mps = in.commanded_mps = 0.0;
    d = s.Step(in, 4.0, kDt);
    EXPECT_EQ(d.mode, Mode::kSafeStop) << name;  // standing and still blind: it waits
    EXPECT_TRUE(d.request_platoon_stop) << name;
  }
}

TEST(Supervisor, ObstacleBrakingIsAnEmergencyForThePlatoon) {
  Supervisor s = Booted(HealthyLeader());
  SupervisorInputs in = HealthyLeader();
  in.obstacle_brake = true;
  SupervisorDecision d = s.Step(in, 1.0, kDt);
  EXPECT_EQ(d.mode, Mode::kEmergencyStop);
  EXPECT_EQ(d.cause, kFaultObstacle);
  EXPECT_TRUE(d.request_platoon_stop);
  in.obstacle_brake = false;
  in.speed_mps = in.commanded_mps = 0.0;
  d = s.Step(in, 3.0, kDt);
  EXPECT_EQ(d.mode, Mode::kNormal);
}

TEST(Supervisor, TheCentresEstopIsNotRelayed) {
  Supervisor s = Booted(HealthyFollower());
  SupervisorInputs in = HealthyFollower();
  in.center_emergency_stop = true;
  const SupervisorDecision d = s.Step(in, 1.0, kDt);
  EXPECT_EQ(d.mode, Mode::kEmergencyStop);
  EXPECT_FALSE(d.request_platoon_stop);
}

TEST(Supervisor, ASpeedThatDoesNotFollowTheCommandStopsTheTruck) {
  Supervisor s = Booted(HealthyLeader());
  SupervisorInputs in = HealthyLeader();
  in.commanded_mps = 0.8;
  in.speed_mps = 0.2;  // a blocked drive
  SupervisorDecision d;
  int cycle = 0;
  // 1.9 s: lag and transients are not faults.
  for (; cycle < 57; ++cycle) {
    d = s.Step(in, cycle * kDt, kDt);
  }
  EXPECT_EQ(d.mode, Mode::kNormal);
  // 2.2 s: past the 2 s it allows.
  for (; cycle < 66; ++cycle) {
    d = s.Step(in, cycle * kDt, kDt);
  }
  EXPECT_EQ(d.mode, Mode::kSafeStop);
  EXPECT_NE(d.cause & kFaultSpeedMismatch, 0u);
}

TEST(Supervisor, FaultNamesListEveryBit) {
  EXPECT_EQ(FaultNames(kFaultLaneLost | kFaultObstacle), "lane_lost|obstacle");
  EXPECT_EQ(FaultNames(kFaultNone), "");
  EXPECT_EQ(FaultNames(kFaultPredecessorLost | kFaultShutdown | kFaultV2vLossy),
            "predecessor_lost|shutdown|v2v_lossy");
  EXPECT_STREQ(ToString(Mode::kDegraded), "DEGRADED");
}

}  // namespace
}  // namespace cyclops::control
