#include "cyclops/truck/truck_stack.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>

#include "cyclops/sim/world.hpp"

namespace cyclops::truck {
namespace {

using std::chrono::milliseconds;

// One truck on a long straight, its real firmware in the simulator's world, and the stack on
// its link: perfect lane estimates at 30 Hz unless a test withholds them.
struct Rig {
  explicit Rig(std::uint32_t id = 0, double x_m = 1.0)
      : world(sim::Track("straight", {sim::StraightRoad(60.0)}), {Spec(id, x_m)}, 7),
        stack(TruckStackConfig::ForTruck(id), world.truck(0).link(), world.clock()) {}

  static sim::TruckSpec Spec(std::uint32_t id, double x_m) {
    sim::TruckSpec spec = sim::TruckSpec::ForTruck(id, "truck");
    spec.start.rear_axle = {x_m, -0.175};
    return spec;
  }

  // Runs for `seconds`; `each_cycle` runs before every control cycle.
  template <typename F>
  void Run(double seconds, F&& each_cycle) {
    const int steps = static_cast<int>(std::lround(seconds * 1000.0));
    for (int ms = 0; ms < steps; ++ms) {
      stack.Poll();
      if (++since_cycle >= 33) {
        since_cycle = 0;
        if (stack.config().leader() && leader_lidar) {
          stack.OnLidar({world.clock().Now(), obstacle});  // the leader's lidar sees its path
        }
        each_cycle();
        stack.ControlStep(0.033);
      }
      world.Step();
    }
  }
  void Run(double seconds) {
    Run(seconds, [this] { FeedLane(); });
  }

  void FeedLane() {
    const auto& s = world.truck(0).state();
    LaneEstimate lane;
    lane.preview_error_m =
        s.rear_axle.y_m + 0.175 + 1.34 * std::tan(s.tractor_heading_rad) + lane_bias_m;
    lane.heading_error_rad = s.tractor_heading_rad;
    lane.stamp = world.clock().Now();
    stack.OnLane(lane);
    stack.OnCamera({world.clock().Now(), camera_healthy});
  }
  // The gap to a virtual leader whose trailer face is at `face_x_m` on the straight.
  void FeedGap(double face_x_m) {
    TrailerEstimate t;
    t.gap_m = face_x_m - world.truck(0).state().rear_axle.x_m;
    t.lateral_m = face_lateral_m;
    t.stamp = world.clock().Now();
    stack.OnLidar({t.stamp, t});
  }
  // The virtual leader's V2V state.
  PlatoonState Leader(double reference_mps, double target_gap_m) {
    PlatoonState lv;
    lv.sequence = ++leader_sequence;
    lv.stamp = world.clock().Now();
    lv.reference_mps = reference_mps;
    lv.target_speed_mps = reference_mps;
    lv.target_gap_m = target_gap_m;
    return lv;
  }
  void Command(double speed, double gap = 1.2, bool estop = false, bool clear = false) {
    CenterCommand c;
    c.sequence = ++center_sequence;
    c.stamp = world.clock().Now();
    c.target_speed_mps = speed;
    c.target_gap_m = gap;
    c.emergency_stop = estop;
    c.clear_emergency_stop = clear;
    stack.OnCenter(c);
  }
  double speed() const { return static_cast<double>(world.truck(0).plant().speed_mps()); }
  cyclops_link_Mode firmware_mode() const { return world.truck(0).firmware().gate().mode(); }

  sim::World world;
  TruckStack stack;
  bool camera_healthy = true;
  double lane_bias_m = 0.0;  // added to every lane estimate's offset
  bool leader_lidar = true;
  std::optional<TrailerEstimate> obstacle;  // what the leader's lidar reports ahead
  double face_lateral_m = 0.0;
  int since_cycle = 0;
  std::uint32_t center_sequence = 0;
  std::uint32_t leader_sequence = 100;
};

TEST(TruckStack, TheLeaderDrivesTheCentresSpeedInItsLane) {
  Rig rig;
  rig.Run(8.0, [&] {
    rig.FeedLane();
    rig.Command(0.8);
  });
  EXPECT_EQ(rig.stack.mode(), Mode::kNormal) << FaultNames(rig.stack.state().faults);
  EXPECT_EQ(rig.firmware_mode(), cyclops_link_Mode_MODE_ARMED);
  EXPECT_NEAR(rig.speed(), 0.8, 0.03);
  EXPECT_NEAR(rig.stack.state().reference_mps, 0.8, 1e-9);
  EXPECT_NEAR(rig.world.truck(0).state().rear_axle.y_m, -0.175, 0.01);
}

TEST(TruckStack, WithoutTheCentreTheLeaderStaysStopped) {
  Rig rig;
  rig.Run(3.0);
  EXPECT_EQ(rig.stack.mode(), Mode::kSafeStop);
  EXPECT_NE(rig.stack.state().faults & kFaultCenterLost, 0u);
  EXPECT_LT(rig.speed(), 0.01);
}

// Blind, the leader stops as short as it can (an e-stop: the firmware coasts it) and steers by
// the lane it last saw; standing, it waits in a safe stop and keeps asking the platoon to.
TEST(TruckStack, ALostLaneWhileMovingIsAHardStopSteeredAlongTheLastPath) {
  Rig rig;
  rig.Run(7.0, [&] {
    rig.FeedLane();
    rig.Command(1.0);
  });
  ASSERT_NEAR(rig.speed(), 1.0, 0.03);
  rig.Run(0.5, [&] { rig.Command(1.0); });  // lane estimates stop
  EXPECT_EQ(rig.stack.mode(), Mode::kEmergencyStop);
  EXPECT_EQ(rig.firmware_mode(), cyclops_link_Mode_MODE_ESTOP);
  EXPECT_EQ(rig.stack.decision().lateral, control::LateralSource::kLastPath);
  rig.Run(4.5, [&] { rig.Command(1.0); });
  EXPECT_EQ(rig.stack.mode(), Mode::kSafeStop);
  EXPECT_NE(rig.stack.state().faults & kFaultLaneLost, 0u);
  EXPECT_TRUE(rig.stack.state().stop_platoon);
  EXPECT_LT(rig.speed(), 0.02);
  EXPECT_NEAR(rig.world.truck(0).state().rear_axle.y_m, -0.175, 0.01);
}

TEST(TruckStack, TheSafeStopDeceleratesAtItsRate) {
  Rig rig;
  rig.Run(7.0, [&] {
    rig.FeedLane();
    rig.Command(1.0);
  });
  // The centre falls silent: after its 1.5 s timeout, a stop from 1 m/s at 0.5 m/s^2 takes 2 s
  // (plus the speed loop's lag): 1 s in, the reference is at 0.5 m/s.
  rig.Run(1.5 + 1.0);
  EXPECT_NE(rig.stack.state().faults & kFaultCenterLost, 0u);
  EXPECT_EQ(rig.stack.mode(), Mode::kSafeStop);
  EXPECT_NEAR(rig.stack.state().reference_mps, 0.5, 0.05);
  EXPECT_GT(rig.speed(), 0.35);
}

// An e-stop cuts the throttle, not the steering: a truck knocked off its line as the stop
// begins is steered back into its lane while it coasts, on the latched firmware.
TEST(TruckStack, AnEmergencyStopKeepsSteeringTheTruckInItsLane) {
  Rig rig;
  rig.Run(6.0, [&] {
    rig.FeedLane();
    rig.Command(1.0);
  });
  // A lane estimate 5 cm off has put the truck 5 cm right of its lane's centre.
  rig.lane_bias_m = 0.05;
  rig.Run(4.0, [&] {
    rig.FeedLane();
    rig.Command(1.0);
  });
  ASSERT_NEAR(rig.world.truck(0).state().rear_axle.y_m, -0.175 - 0.05, 0.01);
  rig.lane_bias_m = 0.0;
  rig.Command(1.0, 1.2, true);
  double steered_rad = 0.0;
  double servo_rad = 0.0;
  rig.Run(4.0, [&] {
    rig.FeedLane();
    steered_rad = std::max(steered_rad, rig.stack.steer_rad());
    servo_rad = std::max(servo_rad, static_cast<double>(rig.world.truck(0).plant().steering_rad()));
  });
  EXPECT_EQ(rig.firmware_mode(), cyclops_link_Mode_MODE_ESTOP);
  EXPECT_GT(steered_rad, 0.02);  // left, back to the lane's centre
  EXPECT_GT(servo_rad, 0.02);    // and the latched firmware steered so
  EXPECT_LT(rig.speed(), 0.02);
  EXPECT_NEAR(rig.world.truck(0).state().rear_axle.y_m, -0.175, 0.02);
}

TEST(TruckStack, TheCentresEmergencyStopLatchesInTheFirmwareUntilCleared) {
  Rig rig;
  rig.Run(5.0, [&] {
    rig.FeedLane();
    rig.Command(0.8);
  });
  rig.Command(0.8, 1.2, true);
  rig.Run(4.0, [&] { rig.FeedLane(); });  // neutral: the truck coasts to a stop
  EXPECT_EQ(rig.stack.mode(), Mode::kEmergencyStop);
  EXPECT_EQ(rig.firmware_mode(), cyclops_link_Mode_MODE_ESTOP);
  EXPECT_LT(rig.speed(), 0.05);
  rig.Command(0.8, 1.2, false, true);
  rig.Run(6.0, [&] {
    rig.FeedLane();
    rig.Command(0.8);
  });
  EXPECT_EQ(rig.stack.mode(), Mode::kNormal);
  EXPECT_NEAR(rig.speed(), 0.8, 0.05);
}

TEST(TruckStack, AFollowerWaitsForItsPredecessorBeforeItStarts) {
  Rig rig(1);
  const double face_x = rig.world.truck(0).state().rear_axle.x_m + 1.2;
  rig.Run(3.0, [&] {
    rig.FeedLane();
    rig.FeedGap(face_x);
  });
  EXPECT_EQ(rig.stack.mode(), Mode::kSafeStop);
  EXPECT_LT(rig.speed(), 0.01);
}

TEST(TruckStack, AFollowerWaitsUntilItsPredecessorHasTargetsToRelay) {
  Rig rig(1);
  const double face_x = rig.world.truck(0).state().rear_axle.x_m + 1.2;
  rig.Run(3.0, [&] {
    rig.FeedLane();
    rig.FeedGap(face_x);
    rig.stack.OnPlatoonState(rig.Leader(0.0, 0.0));  // booting itself: no targets yet
  });
  EXPECT_EQ(rig.stack.mode(), Mode::kSafeStop);
  EXPECT_DOUBLE_EQ(rig.stack.state().target_gap_m, 0.0);  // nothing to relay either
  rig.Run(0.5, [&] {
    rig.FeedLane();
    rig.FeedGap(face_x);
    rig.stack.OnPlatoonState(rig.Leader(0.0, 1.2));
  });
  EXPECT_EQ(rig.stack.mode(), Mode::kNormal);
}

TEST(TruckStack, AFollowerThatLosesItsPredecessorHoldsAWiderGapOnItsLidar) {
  Rig rig(1);
  double leader_x = 2.5;
  rig.Run(12.0, [&] {
    rig.FeedLane();
    leader_x += 0.6 * 0.033;
    rig.FeedGap(leader_x);
    if (rig.world.time_s() < 3.0) {  // V2V for the first 2 s only
      rig.stack.OnPlatoonState(rig.Leader(0.6, 1.2));
    }
  });
  EXPECT_EQ(rig.stack.mode(), Mode::kDegraded);
  EXPECT_NE(rig.stack.state().faults & kFaultPredecessorLost, 0u);
  EXPECT_DOUBLE_EQ(rig.stack.gap_reference_m(), 1.8);
  // Sensor only, the feed-forward is the leader's speed as the lidar shows it (this truck's
  // speed less the gap's closing rate), so the gap settles on its reference; with a feed-forward
  // of 0 the P term alone would hold 0.6 m/s only 1.2 m wider still.
  EXPECT_NEAR(rig.stack.state().gap_m, 1.8, 0.1);
  EXPECT_NEAR(rig.stack.state().speed_mps, 0.6, 0.05);
}

TEST(TruckStack, AFollowerFeedsItsPredecessorsReferenceForwardAndIgnoresStaleStates) {
  Rig rig(1);
  double leader_x = 2.2;
  rig.Run(10.0, [&] {
    rig.FeedLane();
    leader_x += 0.7 * 0.033;
    rig.FeedGap(leader_x);
    const PlatoonState lv = rig.Leader(0.7, 1.0);
    rig.stack.OnPlatoonState(lv);
    PlatoonState late = lv;
    late.sequence = lv.sequence - 5;
    late.reference_mps = 0.0;
    late.stop_platoon = true;
    rig.stack.OnPlatoonState(late);  // reordered by the network: ignored
  });
  EXPECT_EQ(rig.stack.mode(), Mode::kNormal) << FaultNames(rig.stack.state().faults);
  EXPECT_NEAR(rig.stack.state().gap_m, 1.0, 0.02);
  EXPECT_NEAR(rig.speed(), 0.7, 0.03);
  EXPECT_DOUBLE_EQ(rig.stack.state().target_gap_m, 1.0);  // relayed to the next truck
}

// A follower driving behind a virtual leader at 0.7 m/s with V2V, for `seconds`.
template <typename F>
void Follow(Rig& rig, double& leader_x, double seconds, F&& extra) {
  rig.Run(seconds, [&] {
    rig.FeedLane();
    leader_x += 0.7 * 0.033;
    rig.FeedGap(leader_x);
    rig.stack.OnPlatoonState(rig.Leader(0.7, 1.0));
    extra();
  });
}

TEST(TruckStack, AFollowerWhoseCameraFailsFollowsTheTrailerAndAsksThePlatoonToStop) {
  Rig rig(1);
  double leader_x = 2.2;
  Follow(rig, leader_x, 8.0, [] {});
  ASSERT_EQ(rig.stack.mode(), Mode::kNormal);
  rig.camera_healthy = false;
  rig.face_lateral_m = 0.05;  // the trailer ahead drifts left
  Follow(rig, leader_x, 0.5, [] {});
  EXPECT_EQ(rig.stack.mode(), Mode::kDegraded);
  EXPECT_EQ(rig.stack.decision().lateral, control::LateralSource::kTrailerFollow);
  EXPECT_NE(rig.stack.decision().cause & kFaultCameraUnhealthy, 0u);
  EXPECT_TRUE(rig.stack.state().stop_platoon);
  EXPECT_GT(rig.stack.steer_rad(), 0.0);  // towards the trailer
  // The leader here does not stop; the follower slows to a stop on its own.
  Follow(rig, leader_x, 4.0, [] {});
  EXPECT_LT(rig.speed(), 0.02);
  EXPECT_EQ(rig.stack.mode(), Mode::kDegraded);
  ASSERT_FALSE(rig.stack.transitions().empty());
  EXPECT_EQ(rig.stack.transitions().back().to, Mode::kDegraded);
}

TEST(TruckStack, AFollowerOnALossyV2vLinkReportsItAndHoldsAWiderGap) {
  Rig rig(1);
  double leader_x = 2.2;
  Follow(rig, leader_x, 8.0, [] {});
  ASSERT_EQ(rig.stack.mode(), Mode::kNormal);
  ASSERT_NEAR(rig.stack.state().gap_m, 1.0, 0.03);

  // 20 % of the predecessor's states lost at random: never silent for the 500 ms timeout.
  std::mt19937 rng(11);
  double min_gap_m = rig.stack.state().gap_m;
  const auto lossy = [&] {
    rig.FeedLane();
    leader_x += 0.7 * 0.033;
    rig.FeedGap(leader_x);
    const PlatoonState lv = rig.Leader(0.7, 1.0);  // sent, and numbered, either way
    if (rng() >= static_cast<std::uint32_t>(0.2 * 4294967296.0)) {
      rig.stack.OnPlatoonState(lv);
    }
    min_gap_m = std::min(min_gap_m, rig.stack.state().gap_m);
  };
  rig.Run(2.5, lossy);
  EXPECT_EQ(rig.stack.mode(), Mode::kDegraded);
  EXPECT_EQ(rig.stack.decision().cause, kFaultV2vLossy);
  EXPECT_EQ(FaultNames(rig.stack.state().cause), "v2v_lossy");
  EXPECT_NEAR(rig.stack.predecessor_link().loss_fraction(), 0.2, 0.1);
  rig.Run(10.0, lossy);
  EXPECT_EQ(rig.stack.mode(), Mode::kDegraded);
  EXPECT_EQ(rig.stack.decision().cause, kFaultV2vLossy);
  EXPECT_TRUE(rig.stack.decision().feed_forward);
  // The wider gap, reached gently; with the feed-forward on, the truck keeps the leader's pace.
  EXPECT_DOUBLE_EQ(rig.stack.gap_reference_m(), 1.5);
  EXPECT_NEAR(rig.stack.state().gap_m, 1.5, 0.05);
  EXPECT_NEAR(rig.speed(), 0.7, 0.03);
  EXPECT_GT(min_gap_m, 0.95);
  // One degradation, for this cause only: the link never counted as lost.
  ASSERT_EQ(rig.stack.transitions().size(), 2u);
  EXPECT_EQ(rig.stack.transitions().back().to, Mode::kDegraded);
  EXPECT_EQ(rig.stack.transitions().back().cause, kFaultV2vLossy);

  // The link is good again: NORMAL once the losses have slid out of the window (~2 s).
  Follow(rig, leader_x, 2.5, [] {});
  EXPECT_EQ(rig.stack.mode(), Mode::kNormal) << FaultNames(rig.stack.state().faults);
  EXPECT_EQ(rig.stack.state().faults, kFaultNone);
  Follow(rig, leader_x, 8.0, [] {});
  EXPECT_DOUBLE_EQ(rig.stack.gap_reference_m(), 1.0);
  EXPECT_NEAR(rig.stack.state().gap_m, 1.0, 0.03);
}

TEST(TruckStack, AFollowerThatLosesItsLidarWhileMovingStopsHard) {
  Rig rig(1);
  double leader_x = 2.2;
  Follow(rig, leader_x, 8.0, [] {});
  ASSERT_NEAR(rig.speed(), 0.7, 0.05);
  const auto blind = [&] {
    rig.FeedLane();
    rig.stack.OnPlatoonState(rig.Leader(0.7, 1.0));
  };
  rig.Run(0.6, blind);
  EXPECT_EQ(rig.stack.mode(), Mode::kEmergencyStop);
  EXPECT_NE(rig.stack.decision().cause & kFaultTrailerLost, 0u);
  EXPECT_EQ(rig.firmware_mode(), cyclops_link_Mode_MODE_ESTOP);
  EXPECT_TRUE(rig.stack.state().stop_platoon);
  // Stopped, the e-stop is released to a safe stop that waits for the trailer.
  rig.Run(4.0, blind);
  EXPECT_LT(rig.speed(), 0.05);
  EXPECT_EQ(rig.stack.mode(), Mode::kSafeStop);
  EXPECT_NE(rig.firmware_mode(), cyclops_link_Mode_MODE_ESTOP);
  EXPECT_TRUE(rig.stack.state().stop_platoon);
}

TEST(TruckStack, AnotherTrucksStopRequestStopsTheLeader) {
  Rig rig;
  rig.Run(7.0, [&] {
    rig.FeedLane();
    rig.Command(1.0);
  });
  ASSERT_EQ(rig.stack.mode(), Mode::kNormal);
  PlatoonState fv2;
  fv2.truck_id = 2;
  fv2.sequence = 1;
  fv2.stop_platoon = true;
  rig.stack.OnPlatoonState(fv2);
  rig.Run(4.0, [&] {
    rig.FeedLane();
    rig.Command(1.0);
  });
  EXPECT_EQ(rig.stack.mode(), Mode::kSafeStop);
  EXPECT_EQ(rig.stack.decision().cause, kFaultPlatoonStop);
  EXPECT_FALSE(rig.stack.state().stop_platoon);  // not relayed
  EXPECT_LT(rig.speed(), 0.02);
  // Withdrawn: the platoon drives on.
  fv2.sequence = 2;
  fv2.stop_platoon = false;
  rig.stack.OnPlatoonState(fv2);
  rig.Run(5.0, [&] {
    rig.FeedLane();
    rig.Command(1.0);
  });
  EXPECT_EQ(rig.stack.mode(), Mode::kNormal);
  EXPECT_GT(rig.speed(), 0.5);
}

TEST(TruckStack, TheLeaderBrakesForAnObstacleInItsPathAndStopsShortOfIt) {
  Rig rig;
  const double obstacle_x = 9.0;
  rig.Run(12.0, [&] {
    rig.FeedLane();
    rig.Command(1.2);
    const double gap = obstacle_x - (rig.world.truck(0).state().rear_axle.x_m + 0.30);
    if (gap < 3.0) {  // the lidar's lane gate reaches this far
      TrailerEstimate o;
      o.gap_m = gap;
      o.stamp = rig.world.clock().Now();
      rig.obstacle = o;
    }
  });
  const double gap = obstacle_x - (rig.world.truck(0).state().rear_axle.x_m + 0.30);
  EXPECT_LT(rig.speed(), 0.01);
  EXPECT_GT(gap, 0.1);
  EXPECT_LT(gap, 0.6);
}

TEST(TruckStack, AShutdownStopsTheTruckAndTheFirmwareAcknowledgesItDisarmed) {
  Rig rig;
  const auto drive = [&] {
    rig.FeedLane();
    rig.Command(0.8);
  };
  rig.Run(6.0, drive);
  ASSERT_NEAR(rig.speed(), 0.8, 0.05);
  rig.stack.BeginShutdown();
  rig.Run(0.5, drive);
  EXPECT_EQ(rig.stack.mode(), Mode::kSafeStop);
  EXPECT_NE(rig.stack.decision().cause & kFaultShutdown, 0u);
  EXPECT_TRUE(rig.stack.state().stop_platoon);
  EXPECT_FALSE(rig.stack.shutdown_acknowledged());  // still rolling
  rig.Run(4.0, drive);
  EXPECT_LT(rig.speed(), 0.02);
  EXPECT_TRUE(rig.stack.shutdown_acknowledged());
  EXPECT_NE(rig.firmware_mode(), cyclops_link_Mode_MODE_ARMED);
}

TEST(TruckStack, TheLeaderWithoutLidarScansStops) {
  Rig rig;
  rig.Run(6.0, [&] {
    rig.FeedLane();
    rig.Command(1.0);
  });
  ASSERT_EQ(rig.stack.mode(), Mode::kNormal);
  rig.leader_lidar = false;
  rig.Run(4.0, [&] {
    rig.FeedLane();
    rig.Command(1.0);
  });
  EXPECT_EQ(rig.stack.mode(), Mode::kSafeStop);
  EXPECT_NE(rig.stack.decision().cause & kFaultLidarLost, 0u);
  EXPECT_LT(rig.speed(), 0.05);
}

}  // namespace
}  // namespace cyclops::truck
