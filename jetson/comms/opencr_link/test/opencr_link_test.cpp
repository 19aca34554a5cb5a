#include "cyclops/comms/opencr_link.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "cyclops/common/memory_stream.hpp"
#include "cyclops/comms/param_replies.hpp"
#include "cyclops/fw/firmware.hpp"
#include "cyclops/fw/testing/fake_board.hpp"

namespace cyclops::comms {
namespace {

using std::chrono::milliseconds;

// The Jetson link and the real firmware core in one process, wired back to back, on one time
// base. `connected` lets a test cut the wire.
class LinkBench : public ::testing::Test {
 protected:
  explicit LinkBench(OpencrLinkConfig config = {})
      : firmware_(fake_.board(), fw::Params::ForTruck(1), "bench-fw"),
        link_(stream_, clock_, config) {}

  void Step(int ms) {
    for (int i = 0; i < ms; ++i) {
      clock_.Advance(milliseconds(1));
      fake_.clock.now_us += 1000;
      link_.Poll();
      Carry();
      firmware_.Poll();
      Carry();
    }
  }

  void Carry() {
    if (connected) {
      fake_.link.Inject(stream_.written);
      stream_.Feed(fake_.link.tx);
      to_firmware.insert(to_firmware.end(), stream_.written.begin(), stream_.written.end());
    }
    stream_.written.clear();
    fake_.link.tx.clear();
  }

  // Drives with a setpoint refreshed every millisecond, as the truck program's loop would.
  void Drive(int ms, float speed, float steer = 0.0f) {
    for (int i = 0; i < ms; ++i) {
      link_.SetDriveSetpoint(speed, steer);
      Step(1);
    }
  }

  // DriveCommands the link put on the wire since the last call.
  std::vector<cyclops_link_DriveCommand> SentCommands() {
    std::vector<cyclops_link_DriveCommand> out;
    link::Endpoint decoder;
    decoder.Receive(to_firmware, [&](const link::AnyMessage& m) {
      if (m.type == link::MessageType::kDriveCommand) {
        out.push_back(m.drive_command);
      }
    });
    to_firmware.clear();
    return out;
  }

  ManualClock clock_;
  MemoryStream stream_;
  fw::testing::FakeBoard fake_;
  fw::Firmware firmware_;
  OpencrLink link_;
  bool connected = true;
  std::vector<std::uint8_t> to_firmware;
};

TEST_F(LinkBench, HandshakesWithACompatibleFirmware) {
  Step(5);
  ASSERT_EQ(link_.state(), LinkState::kConnected) << link_.status_message();
  ASSERT_TRUE(link_.firmware().has_value());
  EXPECT_EQ(link_.firmware()->build_id, "bench-fw");
  EXPECT_EQ(link_.firmware()->truck_id, 1u);
  EXPECT_EQ(link_.firmware()->schema_hash, link::kSchemaHash);
  Step(50);
  ASSERT_TRUE(link_.telemetry().has_value());
  EXPECT_EQ(link_.telemetry()->message.mode, cyclops_link_Mode_MODE_DISARMED);
}

TEST_F(LinkBench, ArmsOnRequestAndDrivesAtFiftyHertz) {
  Step(5);
  Drive(30, 0.0f);
  ASSERT_TRUE(link_.telemetry().has_value());
  EXPECT_EQ(link_.telemetry()->message.mode, cyclops_link_Mode_MODE_DISARMED);
  ASSERT_TRUE(link_.Arm());
  SentCommands();
  Drive(1000, 1.0f, 0.05f);
  EXPECT_EQ(link_.telemetry()->message.mode, cyclops_link_Mode_MODE_ARMED);
  EXPECT_FALSE(link_.arm_pending());
  EXPECT_GT(fake_.esc.pulse_us, 1600);
  EXPECT_GT(fake_.servo.pulse_us, 1480);
  const auto sent = SentCommands();
  EXPECT_GE(sent.size(), 49u);
  EXPECT_LE(sent.size(), 51u);
  // Only the commands until the firmware reported ARMED carry the arm flag.
  std::size_t with_arm = 0;
  for (const auto& c : sent) {
    with_arm += c.arm ? 1 : 0;
  }
  EXPECT_GE(with_arm, 1u);
  EXPECT_LE(with_arm, 3u);
  const LinkStatistics stats = link_.statistics();
  EXPECT_GT(stats.commands_acknowledged, 40u);
  EXPECT_GT(stats.round_trip.samples, 40u);
  EXPECT_LE(stats.round_trip.max, milliseconds(3));
  EXPECT_EQ(stats.local.crc_errors, 0u);
}

TEST_F(LinkBench, StopsCommandingWhenTheSetpointGoesStaleAndTheFirmwareFailsSafe) {
  Step(5);
  link_.Arm();
  Drive(200, 1.0f);
  ASSERT_EQ(link_.telemetry()->message.mode, cyclops_link_Mode_MODE_ARMED);
  SentCommands();
  Step(300);  // the caller stopped updating its setpoint
  EXPECT_TRUE(link_.setpoint_stale());
  EXPECT_LE(SentCommands().size(), 6u);  // those within the 100 ms setpoint timeout only
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_FAILSAFE);
  EXPECT_EQ(link_.state(), LinkState::kConnected);  // telemetry still flows
}

TEST_F(LinkBench, DeclaresTheLinkLostWhenTelemetryStops) {
  Step(5);
  link_.Arm();
  Drive(100, 0.8f);
  connected = false;
  int ms = 0;
  while (link_.state() == LinkState::kConnected && ms < 1000) {
    link_.SetDriveSetpoint(0.8f, 0.0f);
    Step(1);
    ++ms;
  }
  EXPECT_EQ(link_.state(), LinkState::kLost);
  EXPECT_GE(ms, 180);
  EXPECT_LE(ms, 222);
  EXPECT_NE(link_.status_message().find("no telemetry"), std::string::npos);
  EXPECT_EQ(link_.statistics().link_losses, 1u);
}

TEST_F(LinkBench, NeverReArmsByItselfAfterTheLinkComesBack) {
  Step(5);
  link_.Arm();
  Drive(100, 0.8f);
  connected = false;
  Drive(700, 0.8f);  // long enough for the firmware to disarm
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_DISARMED);
  connected = true;
  Drive(500, 0.8f);
  EXPECT_EQ(link_.state(), LinkState::kConnected) << link_.status_message();
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_DISARMED);
  EXPECT_EQ(fake_.esc.pulse_us, 1500);
  link_.Arm();
  Drive(100, 0.8f);
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_ARMED);
}

TEST_F(LinkBench, EstopLatchesAndClears) {
  Step(5);
  link_.Arm();
  Drive(100, 1.0f);
  link_.EmergencyStop();
  Step(1);
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_ESTOP);
  Step(200);  // no setpoint: e-stop commands keep flowing all the same
  const auto sent = SentCommands();
  ASSERT_FALSE(sent.empty());
  EXPECT_TRUE(sent.back().estop);
  EXPECT_EQ(fake_.esc.pulse_us, 1500);
  link_.ClearEmergencyStop();
  Step(100);
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_DISARMED);
  const auto clearing = SentCommands();
  ASSERT_FALSE(clearing.empty());
  EXPECT_TRUE(clearing.front().clear_estop);
  // Confirmed by telemetry: with no setpoint, the link goes quiet again.
  Step(100);
  EXPECT_TRUE(SentCommands().empty());
}

TEST_F(LinkBench, ReconnectsAfterAFirmwareRestart) {
  Step(5);
  link_.Arm();
  Drive(100, 1.0f);
  // A reset: the firmware announces itself with session 0 and holds no session.
  fw::testing::FakeBoard rebooted;
  link::Endpoint fresh;
  cyclops_link_Hello boot = cyclops_link_Hello_init_zero;
  boot.protocol_version = link::kProtocolVersion;
  boot.schema_hash = link::kSchemaHash;
  boot.role = cyclops_link_Role_ROLE_FIRMWARE;
  boot.truck_id = 1;
  boot.reset_cause = cyclops_link_ResetCause_RESET_CAUSE_INDEPENDENT_WATCHDOG;
  stream_.Feed(fresh.EncodeAfterDelimiter(boot));
  link_.Poll();
  EXPECT_EQ(link_.state(), LinkState::kConnecting);
  EXPECT_NE(link_.status_message().find("INDEPENDENT_WATCHDOG"), std::string::npos);
  Drive(300, 1.0f);
  EXPECT_EQ(link_.state(), LinkState::kConnected);
  EXPECT_EQ(link_.statistics().firmware_restarts, 1u);
  EXPECT_FALSE(link_.arm_pending());
}

TEST_F(LinkBench, NoticesARestartWhoseHelloWasLost) {
  Step(5);
  link_.Arm();
  Drive(100, 1.0f);
  // Telemetry from a firmware whose clock started over, with no Hello before it.
  link::Endpoint rebooted;
  cyclops_link_Telemetry t = cyclops_link_Telemetry_init_zero;
  t.mcu_time_us = 1000;
  t.mode = cyclops_link_Mode_MODE_DISARMED;
  stream_.Feed(rebooted.Encode(t));
  link_.Poll();
  EXPECT_EQ(link_.state(), LinkState::kConnecting);
  EXPECT_EQ(link_.statistics().firmware_restarts, 1u);
  Drive(300, 1.0f);
  EXPECT_EQ(link_.state(), LinkState::kConnected);
  EXPECT_FALSE(link_.arm_pending());
}

TEST_F(LinkBench, SetsAndListsParameters) {
  Step(5);
  const std::uint32_t set_id = link_.SetParam(cyclops_link_ParamId_PARAM_SPEED_KP, 0.9f);
  const std::uint32_t bad_id = link_.SetParam(cyclops_link_ParamId_PARAM_SPEED_KP, 99.0f);
  const std::uint32_t all_id = link_.RequestAllParams();
  Step(50);
  const auto set = link_.TakeParamValues(set_id);
  ASSERT_EQ(set.size(), 1u);
  EXPECT_EQ(set[0].status, cyclops_link_ParamStatus_PARAM_STATUS_OK);
  const auto bad = link_.TakeParamValues(bad_id);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0].status, cyclops_link_ParamStatus_PARAM_STATUS_OUT_OF_RANGE);
  const auto all = link_.TakeParamValues(all_id);
  EXPECT_EQ(all.size(), fw::ParamSpecs().size());
  EXPECT_TRUE(link_.TakeParamValues(all_id).empty());  // taken once
  EXPECT_FLOAT_EQ(firmware_.params().speed_kp, 0.9f);
}

// Two requesters on one link (a tool's read and a sweep's write): each takes its own reply,
// whoever asks first, and the other's stays for it.
TEST_F(LinkBench, EachRequesterTakesOnlyItsOwnReplies) {
  Step(5);
  const std::uint32_t read_id = link_.RequestParam(cyclops_link_ParamId_PARAM_SPEED_KP);
  const std::uint32_t write_id = link_.SetParam(cyclops_link_ParamId_PARAM_SPEED_KI_PER_S, 0.5f);
  ASSERT_NE(read_id, write_id);
  Step(20);
  const auto written = link_.TakeParamValues(write_id);
  ASSERT_EQ(written.size(), 1u);
  EXPECT_EQ(written[0].id, cyclops_link_ParamId_PARAM_SPEED_KI_PER_S);
  EXPECT_FLOAT_EQ(written[0].value, 0.5f);
  Step(20);
  const auto read = link_.TakeParamValues(read_id);
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].id, cyclops_link_ParamId_PARAM_SPEED_KP);
  EXPECT_EQ(read[0].request_id, read_id);
}

// The blocking wait: the link pumped, the firmware stepped between polls, until every
// parameter of a ParamGet-all has come; a reply to another request is left alone.
TEST_F(LinkBench, AwaitsOneRequestsRepliesPumpingTheLink) {
  Step(5);
  const std::uint32_t other_id = link_.SetParam(cyclops_link_ParamId_PARAM_SPEED_KP, 0.9f);
  ParamReplies all(link_.RequestAllParams(), clock_.Now(), 1.0, fw::ParamSpecs().size());
  int steps = 0;
  const auto step_firmware = [&] {
    ++steps;
    clock_.Advance(milliseconds(1));
    fake_.clock.now_us += 1000;
    Carry();
    firmware_.Poll();
    Carry();
    return true;
  };
  ASSERT_TRUE(AwaitParamReplies(link_, clock_, all, step_firmware));
  EXPECT_LT(steps, 100);
  ASSERT_EQ(all.values().size(), fw::ParamSpecs().size());
  for (const cyclops_link_ParamValue& v : all.values()) {
    EXPECT_EQ(v.request_id, all.request_id());
    EXPECT_EQ(v.status, cyclops_link_ParamStatus_PARAM_STATUS_OK);
  }
  EXPECT_FALSE(all.Expired(clock_.Now()));
  EXPECT_EQ(link_.TakeParamValues(other_id).size(), 1u);
}

// No answer (the cable cut): the wait ends when the timeout has passed, and a caller's false
// (Ctrl-C) ends it at once.
TEST_F(LinkBench, GivesUpOnAParamRequestAfterItsTimeout) {
  Step(5);
  connected = false;
  const TimePoint sent = clock_.Now();
  ParamReplies lost(link_.RequestParam(cyclops_link_ParamId_PARAM_SPEED_KP), sent, 0.25);
  const auto tick = [&] {
    clock_.Advance(milliseconds(1));
    return true;
  };
  EXPECT_FALSE(AwaitParamReplies(link_, clock_, lost, tick));
  EXPECT_TRUE(lost.values().empty());
  EXPECT_TRUE(lost.Expired(clock_.Now()));
  EXPECT_EQ(clock_.Now() - sent, milliseconds(251));

  ParamReplies stopped(link_.RequestParam(cyclops_link_ParamId_PARAM_SPEED_KP), clock_.Now(), 1.0);
  int calls = 0;
  EXPECT_FALSE(AwaitParamReplies(link_, clock_, stopped, [&] { return ++calls < 3; }));
  EXPECT_EQ(calls, 3);
}

TEST_F(LinkBench, ShrugsOffLineNoise) {
  Step(5);
  link_.Arm();
  Drive(50, 0.5f);
  std::vector<std::uint8_t> noise(300);
  for (std::size_t i = 0; i < noise.size(); ++i) {
    noise[i] = static_cast<std::uint8_t>(i * 37 + 11);
  }
  stream_.Feed(noise);
  fake_.link.Inject(noise);
  Drive(200, 0.5f);
  EXPECT_EQ(link_.state(), LinkState::kConnected);
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_ARMED);
  EXPECT_GT(link_.statistics().local.frames_ok, 10u);
  const auto remote = link_.remote_counters();
  ASSERT_TRUE(remote.has_value());
  EXPECT_GE(remote->crc_errors + remote->cobs_errors + remote->runt_frames +
                remote->oversize_frames + remote->unknown_versions,
            1u);
}

// A firmware that speaks another schema: scripted, since the real core matches by construction.
TEST(OpencrLinkRejects, AFirmwareWithAnotherSchema) {
  ManualClock clock;
  MemoryStream stream;
  OpencrLink link(stream, clock);
  link.Poll();
  link::Endpoint firmware;
  cyclops_link_Hello hello = cyclops_link_Hello_init_zero;
  hello.protocol_version = link::kProtocolVersion;
  hello.schema_hash = link::kSchemaHash ^ 0x00FF0000u;
  hello.role = cyclops_link_Role_ROLE_FIRMWARE;
  std::strcpy(hello.build_id, "v0.0-old");
  stream.Feed(firmware.EncodeAfterDelimiter(hello));
  link.Poll();
  EXPECT_EQ(link.state(), LinkState::kRejected);
  EXPECT_NE(link.status_message().find("schema"), std::string::npos);
  EXPECT_NE(link.status_message().find("v0.0-old"), std::string::npos);
  EXPECT_FALSE(link.Arm());
  // Nothing but heartbeats from now on.
  stream.written.clear();
  for (int i = 0; i < 100; ++i) {
    link.SetDriveSetpoint(1.0f, 0.0f);
    clock.Advance(milliseconds(10));
    link.Poll();
  }
  link::Endpoint decoder;
  std::size_t commands = 0;
  std::size_t heartbeats = 0;
  decoder.Receive(stream.written, [&](const link::AnyMessage& m) {
    commands += m.type == link::MessageType::kDriveCommand ? 1 : 0;
    heartbeats += m.type == link::MessageType::kHeartbeat ? 1 : 0;
  });
  EXPECT_EQ(commands, 0u);
  EXPECT_GE(heartbeats, 4u);  // 5 Hz for a second
}

TEST(OpencrLinkRejects, AFirmwareOfAnotherTruck) {
  ManualClock clock;
  MemoryStream stream;
  OpencrLinkConfig config;
  config.expected_truck_id = 2;
  OpencrLink link(stream, clock, config);
  link.Poll();
  link::Endpoint firmware;
  cyclops_link_Hello hello = cyclops_link_Hello_init_zero;
  hello.protocol_version = link::kProtocolVersion;
  hello.schema_hash = link::kSchemaHash;
  hello.role = cyclops_link_Role_ROLE_FIRMWARE;
  hello.truck_id = 1;
  stream.Feed(firmware.EncodeAfterDelimiter(hello));
  link.Poll();
  EXPECT_EQ(link.state(), LinkState::kRejected);
  EXPECT_NE(link.status_message().find("truck 1"), std::string::npos);
}

TEST(OpencrLinkStream, ReportsAStreamErrorWhileConnecting) {
  ManualClock clock;
  MemoryStream stream;
  stream.read_error = Status(StatusCode::kUnavailable, "/dev/ttyACM0: device unplugged");
  OpencrLink link(stream, clock);
  link.Poll();
  EXPECT_EQ(link.state(), LinkState::kConnecting);
  EXPECT_EQ(link.status_message(), "/dev/ttyACM0: device unplugged");
  EXPECT_GE(link.statistics().stream_errors, 1u);
}

}  // namespace
}  // namespace cyclops::comms
