#include "cyclops/fw/command_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cyclops::fw {
namespace {

constexpr CommandGate::Config kConfig{100'000, 500'000, 2.0f, 2.0f};
// The encoder's verdict, as Update takes it: 1 cm a count.
constexpr float kMetresPerCount = 0.01f;
constexpr CommandGate::Motion kStanding{false, 0, kMetresPerCount};
constexpr CommandGate::Motion kRolling{true, 0, kMetresPerCount};
CommandGate::Motion RolledTo(float distance_m) {
  return {true, static_cast<std::int32_t>(std::lround(distance_m / kMetresPerCount)),
          kMetresPerCount};
}

cyclops_link_DriveCommand Command(std::uint32_t sequence, float speed, bool arm = false) {
  cyclops_link_DriveCommand c = cyclops_link_DriveCommand_init_zero;
  c.sequence = sequence;
  c.speed_ref_mps = speed;
  c.steering_rad = 0.1f;
  c.arm = arm;
  return c;
}

TEST(CommandGate, StartsDisarmedAndIgnoresCommandsWithoutArm) {
  CommandGate gate(kConfig);
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_DISARMED);
  EXPECT_EQ(gate.OnCommand(Command(1, 1.0f), 0), CommandVerdict::kNotArmed);
  EXPECT_FALSE(gate.outputs_live());
  EXPECT_EQ(gate.speed_target_mps(), 0.0f);
}

TEST(CommandGate, ArmsAndFollowsFreshCommands) {
  CommandGate gate(kConfig);
  EXPECT_EQ(gate.OnCommand(Command(1, 0.8f, true), 0), CommandVerdict::kAccepted);
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_ARMED);
  EXPECT_FLOAT_EQ(gate.speed_target_mps(), 0.8f);
  EXPECT_FLOAT_EQ(gate.steering_target_rad(), 0.1f);
  EXPECT_EQ(gate.OnCommand(Command(2, 1.1f), 20'000), CommandVerdict::kAccepted);
  EXPECT_FLOAT_EQ(gate.speed_target_mps(), 1.1f);
}

TEST(CommandGate, DropsStaleDuplicateAndNonFiniteCommands) {
  CommandGate gate(kConfig);
  gate.OnCommand(Command(10, 0.5f, true), 0);
  EXPECT_EQ(gate.OnCommand(Command(10, 1.5f), 1000), CommandVerdict::kStale);
  EXPECT_EQ(gate.OnCommand(Command(9, 1.5f), 1000), CommandVerdict::kStale);
  EXPECT_EQ(gate.OnCommand(Command(11, std::nanf("")), 1000), CommandVerdict::kNotFinite);
  auto inf = Command(12, 0.5f);
  inf.steering_rad = INFINITY;
  EXPECT_EQ(gate.OnCommand(inf, 1000), CommandVerdict::kNotFinite);
  EXPECT_FLOAT_EQ(gate.speed_target_mps(), 0.5f);
  EXPECT_EQ(gate.last_accepted_us(), 0u);
}

TEST(CommandGate, AcceptsSequencesAcrossThe32BitWrap) {
  CommandGate gate(kConfig);
  gate.OnCommand(Command(0xFFFFFFFFu, 0.5f, true), 0);
  EXPECT_EQ(gate.OnCommand(Command(0, 0.6f), 1000), CommandVerdict::kAccepted);
}

TEST(CommandGate, ClampsSpeedToTheForwardRange) {
  CommandGate gate(kConfig);
  gate.OnCommand(Command(1, 9.0f, true), 0);
  EXPECT_FLOAT_EQ(gate.speed_target_mps(), 2.0f);
  gate.OnCommand(Command(2, -1.0f), 0);
  EXPECT_FLOAT_EQ(gate.speed_target_mps(), 0.0f);
}

TEST(CommandGate, FailsSafeAfterTheCommandTimeoutAndRampsDown) {
  CommandGate gate(kConfig);
  gate.OnCommand(Command(1, 1.0f, true), 0);
  gate.Update(90'000, 0.01f, kRolling);
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_ARMED);
  gate.Update(100'000, 0.01f, kRolling);
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_FAILSAFE);
  EXPECT_EQ(gate.mode_cause(), ModeCause::kCommandTimeout);
  EXPECT_FLOAT_EQ(gate.speed_target_mps(), 1.0f - 2.0f * 0.01f);
  for (std::uint64_t t = 110'000; t < 500'000; t += 10'000) {
    gate.Update(t, 0.01f, kRolling);
  }
  EXPECT_NEAR(gate.speed_target_mps(), 1.0f - 2.0f * 0.40f, 1e-5f);  // 40 ramp steps so far
  gate.Update(500'000, 0.01f, kStanding);
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_DISARMED);
  EXPECT_EQ(gate.speed_target_mps(), 0.0f);
  EXPECT_TRUE(gate.timed_out_since_arm());
}

TEST(CommandGate, AFreshCommandBeforeTheDisarmTimeoutResumes) {
  CommandGate gate(kConfig);
  gate.OnCommand(Command(1, 1.0f, true), 0);
  gate.Update(150'000, 0.01f, kStanding);
  ASSERT_EQ(gate.mode(), cyclops_link_Mode_MODE_FAILSAFE);
  EXPECT_EQ(gate.OnCommand(Command(1, 1.0f), 160'000), CommandVerdict::kStale);  // never stale
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_FAILSAFE);
  EXPECT_EQ(gate.OnCommand(Command(2, 0.7f), 170'000), CommandVerdict::kAccepted);
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_ARMED);
  EXPECT_EQ(gate.mode_cause(), ModeCause::kResumed);
}

TEST(CommandGate, AfterDisarmOnlyAnExplicitArmRaisesTheThrottle) {
  CommandGate gate(kConfig);
  gate.OnCommand(Command(1, 1.0f, true), 0);
  gate.Update(100'000, 0.01f, kStanding);
  gate.Update(500'000, 0.01f, kStanding);
  ASSERT_EQ(gate.mode(), cyclops_link_Mode_MODE_DISARMED);
  EXPECT_EQ(gate.OnCommand(Command(2, 1.0f), 510'000), CommandVerdict::kNotArmed);
  EXPECT_EQ(gate.speed_target_mps(), 0.0f);
  EXPECT_EQ(gate.OnCommand(Command(3, 1.0f, true), 520'000), CommandVerdict::kAccepted);
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_ARMED);
}

TEST(CommandGate, EstopLatchesUntilCleared) {
  CommandGate gate(kConfig);
  gate.OnCommand(Command(1, 1.0f, true), 0);
  auto stop = Command(2, 1.0f);
  stop.estop = true;
  EXPECT_EQ(gate.OnCommand(stop, 10'000), CommandVerdict::kAccepted);
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_ESTOP);
  EXPECT_FALSE(gate.outputs_live());
  EXPECT_EQ(gate.OnCommand(Command(3, 1.0f, true), 20'000), CommandVerdict::kEstopLatched);
  gate.StartSession();  // not even a new host session clears it
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_ESTOP);
  auto clear = Command(4, 1.0f, true);
  clear.clear_estop = true;
  EXPECT_EQ(gate.OnCommand(clear, 30'000), CommandVerdict::kAccepted);
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_DISARMED);  // cleared, and still needs an arm
  EXPECT_EQ(gate.OnCommand(Command(5, 1.0f, true), 40'000), CommandVerdict::kAccepted);
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_ARMED);
}

TEST(CommandGate, ANewSessionDisarmsAndForgetsTheSequence) {
  CommandGate gate(kConfig);
  gate.OnCommand(Command(1000, 1.0f, true), 0);
  gate.StartSession();
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_DISARMED);
  EXPECT_EQ(gate.mode_cause(), ModeCause::kNewSession);
  EXPECT_EQ(gate.OnCommand(Command(1, 0.5f, true), 10'000), CommandVerdict::kAccepted);
}

TEST(CommandGate, FailingSafeHoldsTheLastSteeringUntilTheTruckStands) {
  CommandGate gate(kConfig);
  gate.OnCommand(Command(1, 1.0f, true), 0);
  gate.Update(100'000, 0.01f, kRolling);
  ASSERT_EQ(gate.mode(), cyclops_link_Mode_MODE_FAILSAFE);
  EXPECT_TRUE(gate.steering_held());
  EXPECT_FLOAT_EQ(gate.steering_target_rad(), 0.1f);
  // Past the disarm timeout the truck may still roll: the wheels keep their angle.
  gate.Update(600'000, 0.01f, kRolling);
  ASSERT_EQ(gate.mode(), cyclops_link_Mode_MODE_DISARMED);
  EXPECT_EQ(gate.speed_target_mps(), 0.0f);
  EXPECT_FLOAT_EQ(gate.steering_target_rad(), 0.1f);
  gate.Update(610'000, 0.01f, kStanding);
  EXPECT_FALSE(gate.steering_held());
  EXPECT_EQ(gate.steering_target_rad(), 0.0f);
  // Standing and disarmed, it stays centred however it is later rolled.
  gate.Update(620'000, 0.01f, kRolling);
  EXPECT_EQ(gate.steering_target_rad(), 0.0f);
}

TEST(CommandGate, AnEstopCutsPropulsionButKeepsTheHostsSteeringWhileRolling) {
  CommandGate gate(kConfig);
  gate.OnCommand(Command(1, 1.0f, true), 0);
  gate.Update(10'000, 0.01f, kRolling);
  auto stop = Command(2, 1.0f);
  stop.estop = true;
  stop.steering_rad = 0.2f;
  ASSERT_EQ(gate.OnCommand(stop, 20'000), CommandVerdict::kAccepted);
  EXPECT_EQ(gate.speed_target_mps(), 0.0f);
  EXPECT_FLOAT_EQ(gate.steering_target_rad(), 0.2f);
  stop.sequence = 3;
  stop.steering_rad = -0.15f;
  gate.OnCommand(stop, 40'000);
  gate.Update(40'000, 0.01f, kRolling);
  EXPECT_EQ(gate.speed_target_mps(), 0.0f);
  EXPECT_FLOAT_EQ(gate.steering_target_rad(), -0.15f);
  // A command that does not repeat the e-stop steers too; its speed stays latched off.
  EXPECT_EQ(gate.OnCommand(Command(4, 1.0f, true), 50'000), CommandVerdict::kEstopLatched);
  gate.Update(50'000, 0.01f, kRolling);
  EXPECT_EQ(gate.speed_target_mps(), 0.0f);
  EXPECT_FLOAT_EQ(gate.steering_target_rad(), 0.1f);
  // The host falls silent: the last steering holds, with no timeout to straighten it.
  gate.Update(2'000'000, 0.01f, kRolling);
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_ESTOP);
  EXPECT_FLOAT_EQ(gate.steering_target_rad(), 0.1f);
  // Standing: the wheels centre, and the host's steering no longer moves them.
  gate.Update(2'010'000, 0.01f, kStanding);
  EXPECT_EQ(gate.steering_target_rad(), 0.0f);
  stop.sequence = 5;
  gate.OnCommand(stop, 2'020'000);
  EXPECT_EQ(gate.steering_target_rad(), 0.0f);
}

TEST(CommandGate, KeepSteeringLeavesTheWheelsAngle) {
  CommandGate gate(kConfig);
  gate.OnCommand(Command(1, 1.0f, true), 0);
  gate.Update(10'000, 0.01f, kRolling);
  auto stop = Command(2, 0.0f);
  stop.estop = true;
  stop.steering_rad = 0.0f;
  stop.keep_steering = true;
  gate.OnCommand(stop, 20'000);
  EXPECT_FLOAT_EQ(gate.steering_target_rad(), 0.1f);
}

TEST(CommandGate, ANewSessionOfARollingTruckHoldsItsSteering) {
  CommandGate gate(kConfig);
  gate.OnCommand(Command(1, 1.0f, true), 0);
  gate.Update(10'000, 0.01f, kRolling);
  gate.StartSession();
  EXPECT_EQ(gate.mode(), cyclops_link_Mode_MODE_DISARMED);
  EXPECT_FLOAT_EQ(gate.steering_target_rad(), 0.1f);
  EXPECT_EQ(gate.OnCommand(Command(1, 0.5f), 20'000), CommandVerdict::kNotArmed);
  EXPECT_FLOAT_EQ(gate.steering_target_rad(), 0.1f);
  gate.Update(30'000, 0.01f, kStanding);
  EXPECT_EQ(gate.steering_target_rad(), 0.0f);
}

TEST(CommandGate, WithoutTheHostTheWheelsFollowTheLastStopPathByDistance) {
  CommandGate gate(kConfig);
  gate.Update(0, 0.01f, RolledTo(1.00f));
  auto c = Command(1, 1.0f, true);
  c.steering_rad = 0.10f;  // the bend now; it ends 0.4 m on, the path says
  c.stop_path_step_m = 0.2f;
  c.stop_path_rad_count = 4;
  c.stop_path_rad[0] = 0.10f;
  c.stop_path_rad[1] = 0.04f;
  c.stop_path_rad[2] = -0.02f;
  c.stop_path_rad[3] = 0.0f;
  gate.OnCommand(c, 0);
  gate.Update(150'000, 0.01f, RolledTo(1.10f));
  ASSERT_EQ(gate.mode(), cyclops_link_Mode_MODE_FAILSAFE);
  EXPECT_NEAR(gate.steering_target_rad(), 0.10f, 1e-6f);  // between 0 and the first point
  gate.Update(160'000, 0.01f, RolledTo(1.30f));
  EXPECT_NEAR(gate.steering_target_rad(), 0.07f, 1e-5f);  // half way from 0.10 to 0.04
  gate.Update(170'000, 0.01f, RolledTo(1.50f));
  EXPECT_NEAR(gate.steering_target_rad(), 0.01f, 1e-5f);
  gate.Update(700'000, 0.01f, RolledTo(2.50f));  // disarmed by now, still rolling
  ASSERT_EQ(gate.mode(), cyclops_link_Mode_MODE_DISARMED);
  EXPECT_EQ(gate.steering_target_rad(), 0.0f);  // past the path's end its last angle holds
  gate.Update(710'000, 0.01f, {false, 250, kMetresPerCount});
  EXPECT_EQ(gate.steering_target_rad(), 0.0f);
}

TEST(CommandGate, ASilentHostInEstopLeavesTheStopPathToSteer) {
  CommandGate gate(kConfig);
  gate.OnCommand(Command(1, 1.0f, true), 0);
  auto stop = Command(2, 0.0f);
  stop.estop = true;
  stop.steering_rad = 0.2f;
  stop.stop_path_step_m = 0.5f;
  stop.stop_path_rad_count = 1;
  stop.stop_path_rad[0] = 0.0f;
  gate.Update(10'000, 0.01f, RolledTo(0.0f));
  gate.OnCommand(stop, 10'000);
  gate.Update(20'000, 0.01f, RolledTo(0.25f));
  EXPECT_NEAR(gate.steering_target_rad(), 0.1f, 1e-5f);
  // A fresh e-stop command moves the path's origin to where the wheel is now.
  stop.sequence = 3;
  gate.OnCommand(stop, 30'000);
  gate.Update(30'000, 0.01f, RolledTo(0.25f));
  EXPECT_NEAR(gate.steering_target_rad(), 0.2f, 1e-5f);
}

TEST(CommandGate, ABadStopPathIsNoPathAndTheSteeringHolds) {
  CommandGate gate(kConfig);
  auto c = Command(1, 1.0f, true);
  c.stop_path_step_m = 0.2f;
  c.stop_path_rad_count = 2;
  c.stop_path_rad[0] = 0.3f;
  c.stop_path_rad[1] = std::nanf("");
  gate.OnCommand(c, 0);
  gate.Update(150'000, 0.01f, RolledTo(0.3f));
  ASSERT_EQ(gate.mode(), cyclops_link_Mode_MODE_FAILSAFE);
  EXPECT_FLOAT_EQ(gate.steering_target_rad(), 0.1f);
  auto d = Command(2, 1.0f);
  d.stop_path_step_m = -1.0f;
  d.stop_path_rad_count = 1;
  d.stop_path_rad[0] = 0.3f;
  gate.OnCommand(d, 160'000);
  gate.Update(300'000, 0.01f, RolledTo(0.6f));
  EXPECT_FLOAT_EQ(gate.steering_target_rad(), 0.1f);
}

}  // namespace
}  // namespace cyclops::fw
