// The steering trim's premise, on the real firmware core and the simulator's servo: a servo
// whose true centre is 10 us off the firmware's SERVO_CENTER_US, held on a straight by a lane
// keeper (on the simulator's true lateral error and heading), settles with a mean command of
// minus the trim; the estimator finds it, and the corrected centre, sent over the link, takes
// it away. (The scenario runner has no servo-trim setting, so this drives the world itself.)

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cyclops/comms/opencr_link.hpp"
#include "cyclops/comms/param_replies.hpp"
#include "cyclops/sim/track.hpp"
#include "cyclops/sim/world.hpp"
#include "steering_trim.hpp"

namespace cyclops::calibration {
namespace {

constexpr double kSpeedMps = 0.8;

// Drives `seconds` along the x axis (the lane's centre line) and returns the samples at 50 Hz.
std::vector<SteeringSample> DriveStraight(sim::World& world, comms::OpencrLink& link,
                                          double seconds) {
  std::vector<SteeringSample> samples;
  const double end_s = world.time_s() + seconds;
  int ms = 0;
  bool armed = false;
  while (world.time_s() < end_s) {
    link.Poll();
    if (!armed && link.state() == comms::LinkState::kConnected) {
      armed = link.Arm();
    }
    const sim::TractorTrailerState& s = world.truck(0).state();
    const double lateral_m = s.rear_axle.y_m;
    const double steer_rad = -2.0 * lateral_m - 1.0 * s.tractor_heading_rad;
    link.SetDriveSetpoint(static_cast<float>(kSpeedMps), static_cast<float>(steer_rad));
    if (++ms % 20 == 0) {
      samples.push_back({world.time_s(), static_cast<double>(world.truck(0).plant().speed_mps()),
                         steer_rad, lateral_m, false, true});
    }
    world.Step();
  }
  link.ReleaseDrive();
  return samples;
}

TEST(SteeringTrimSim, FindsTheServosTrimAndTheCorrectedCentreRemovesIt) {
  sim::TruckSpec spec = sim::TruckSpec::ForTruck(0, "LV");
  spec.plant.servo_center_us = spec.firmware.servo_center_us + 10.0f;
  sim::World world(sim::Track("straight", {sim::StraightRoad(100.0)}), {spec}, 1);
  comms::OpencrLink link(world.truck(0).link(), world.clock());

  const std::vector<SteeringSample> before = DriveStraight(world, link, 30.0);
  const Result<SteeringTrim> trim = EstimateSteeringTrim(before);
  ASSERT_TRUE(trim.ok()) << trim.status().message();
  // 10 us at the servo's 687.5 us/rad: the wheels point 14.5 mrad right at a zero command.
  const double expected_rad = -10.0 / static_cast<double>(spec.plant.servo_us_per_rad);
  EXPECT_NEAR(trim->trim_rad, expected_rad, 0.0015);
  const ServoCentreCorrection c =
      CorrectServoCentre(*trim, static_cast<double>(spec.firmware.servo_center_us),
                         static_cast<double>(spec.firmware.servo_scale_us_per_rad));
  EXPECT_EQ(c.center_us, static_cast<double>(spec.plant.servo_center_us));

  // Disarmed (the watchdog, 500 ms after the last command), the firmware takes the new centre.
  for (int ms = 0; ms < 1000; ++ms) {
    link.Poll();
    world.Step();
  }
  comms::ParamReplies set(
      link.SetParam(cyclops_link_ParamId_PARAM_SERVO_CENTER_US, static_cast<float>(c.center_us)),
      world.clock().Now(), 0.1);
  ASSERT_TRUE(comms::AwaitParamReplies(link, world.clock(), set, [&] {
    world.Step();
    return true;
  }));
  EXPECT_EQ(set.values().front().status, cyclops_link_ParamStatus_PARAM_STATUS_OK);
  const Result<SteeringTrim> after = EstimateSteeringTrim(DriveStraight(world, link, 30.0));
  ASSERT_TRUE(after.ok()) << after.status().message();
  std::printf("trim %+.5f rad (expected %+.5f), centre %.0f -> %.0f us, trim after %+.5f rad\n",
              trim->trim_rad, expected_rad, static_cast<double>(spec.firmware.servo_center_us),
              c.center_us, after->trim_rad);
  EXPECT_LT(std::abs(after->trim_rad), 0.0015);  // one microsecond of the servo is 1.45 mrad
}

}  // namespace
}  // namespace cyclops::calibration
