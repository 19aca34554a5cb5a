#include "cyclops/fw/firmware.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "cyclops/fw/testing/fake_board.hpp"
#include "cyclops/link/endpoint.hpp"

namespace cyclops::fw {
namespace {

// The firmware on fake hardware, with the host's end of the link beside it.
class FirmwareTest : public ::testing::Test {
 protected:
  FirmwareTest() : firmware_(fake_.board(), Params::ForTruck(1), "test-build") {}

  void SendToFirmware(std::span<const std::uint8_t> frame) { fake_.link.Inject(frame); }

  void Hello(std::uint32_t schema_hash = link::kSchemaHash) {
    cyclops_link_Hello hello = link::HostHello(1);
    hello.schema_hash = schema_hash;
    SendToFirmware(host_.EncodeAfterDelimiter(hello));
  }

  void Drive(float speed, float steer = 0.0f, bool arm = false, bool estop = false,
             bool clear = false) {
    cyclops_link_DriveCommand c = cyclops_link_DriveCommand_init_zero;
    c.sequence = ++command_sequence_;
    c.speed_ref_mps = speed;
    c.steering_rad = steer;
    c.arm = arm;
    c.estop = estop;
    c.clear_estop = clear;
    SendToFirmware(host_.Encode(c));
  }

  // Runs the firmware for `us` of fake time, polling every 1 ms.
  void Run(std::uint64_t us) {
    const std::uint64_t end = fake_.clock.now_us + us;
    while (fake_.clock.now_us < end) {
      firmware_.Poll();
      fake_.clock.now_us += 1000;
    }
    firmware_.Poll();
  }

  // As Run, with the wheel turning at `speed_mps` (the fake encoder's edges follow the clock).
  void RunMoving(std::uint64_t us, float speed_mps) {
    const double metres_per_count = 3.14159265358979 * 0.085 / 60.0;
    const auto edge_us =
        static_cast<std::uint64_t>(metres_per_count / static_cast<double>(speed_mps) * 1e6);
    const std::uint64_t end = fake_.clock.now_us + us;
    while (fake_.clock.now_us < end) {
      fake_.encoder.reading.count = static_cast<std::int32_t>(fake_.clock.now_us / edge_us);
      fake_.encoder.reading.last_edge_us = fake_.clock.now_us / edge_us * edge_us;
      firmware_.Poll();
      fake_.clock.now_us += 1000;
    }
  }

  // Everything the firmware sent since the last call, decoded by the host.
  std::vector<link::AnyMessage> Received() {
    std::vector<link::AnyMessage> out;
    host_.Receive(fake_.link.tx, [&](const link::AnyMessage& m) { out.push_back(m); });
    fake_.link.tx.clear();
    return out;
  }

  template <class Pred>
  std::vector<link::AnyMessage> ReceivedOf(link::MessageType type, Pred&& pred) {
    std::vector<link::AnyMessage> out;
    for (const auto& m : Received()) {
      if (m.type == type && pred(m)) {
        out.push_back(m);
      }
    }
    return out;
  }

  std::vector<link::AnyMessage> ReceivedOf(link::MessageType type) {
    return ReceivedOf(type, [](const link::AnyMessage&) { return true; });
  }

  testing::FakeBoard fake_;
  Firmware firmware_;
  link::Endpoint host_;
  std::uint32_t command_sequence_ = 0;
};

TEST_F(FirmwareTest, AnnouncesItselfAtBootAndAnswersAHostHello) {
  Run(0);
  auto hellos = ReceivedOf(link::MessageType::kHello);
  ASSERT_EQ(hellos.size(), 1u);
  EXPECT_EQ(hellos[0].hello.role, cyclops_link_Role_ROLE_FIRMWARE);
  EXPECT_EQ(hellos[0].hello.schema_hash, link::kSchemaHash);
  EXPECT_EQ(hellos[0].hello.protocol_version, link::kProtocolVersion);
  EXPECT_EQ(hellos[0].hello.truck_id, 1u);
  EXPECT_STREQ(hellos[0].hello.build_id, "test-build");
  EXPECT_EQ(hellos[0].hello.reset_cause, cyclops_link_ResetCause_RESET_CAUSE_POWER_ON);
  Hello();
  Run(0);
  EXPECT_EQ(ReceivedOf(link::MessageType::kHello).size(), 1u);
  EXPECT_TRUE(firmware_.session_open());
}

TEST_F(FirmwareTest, RefusesToDriveWithoutACompatibleSession) {
  Drive(1.0f, 0.0f, true);
  Run(50'000);
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_DISARMED);
  Hello(link::kSchemaHash ^ 1u);
  Drive(1.0f, 0.0f, true);
  Run(50'000);
  EXPECT_FALSE(firmware_.session_open());
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_DISARMED);
  EXPECT_EQ(fake_.esc.pulse_us, 1500);
  EXPECT_EQ(firmware_.link_counters().commands_rejected, 2u);
  const auto logs = ReceivedOf(link::MessageType::kLog, [](const link::AnyMessage& m) {
    return m.log.level == cyclops_link_LogLevel_LOG_LEVEL_ERROR;
  });
  EXPECT_EQ(logs.size(), 1u);
}

TEST_F(FirmwareTest, ArmedCommandsDriveTheEscAndServo) {
  Hello();
  Drive(1.0f, 0.1f, true);
  Run(15'000);  // one control tick
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_ARMED);
  EXPECT_GT(fake_.esc.pulse_us, 1600);  // truck 1: 1 m/s needs ~1690 us
  EXPECT_LT(fake_.esc.pulse_us, 2000);
  EXPECT_GT(fake_.servo.pulse_us, 1480);
  EXPECT_GT(fake_.watchdog.kicks, 0u);
}

TEST_F(FirmwareTest, GoesNeutralWithinTheTimeoutPlusOnePeriodWhenTheHostFallsSilent) {
  Hello();
  const std::uint64_t last_command_us = fake_.clock.now_us;
  Drive(1.0f, 0.0f, true);
  Run(15'000);
  ASSERT_GT(fake_.esc.pulse_us, 1500);
  while (firmware_.gate().mode() == cyclops_link_Mode_MODE_ARMED) {
    Run(1'000);
  }
  const std::uint64_t tripped_us = fake_.clock.now_us - last_command_us;
  EXPECT_LE(tripped_us, 100'000u + 10'000u + 1'000u);
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_FAILSAFE);
  // The throttle is cut in the tick that trips (the ESC is forward-only: the truck coasts).
  EXPECT_EQ(fake_.esc.pulse_us, 1500);
  // The fail-safe ramp (2 m/s^2) reaches zero speed reference in 0.5 s; by the disarm timeout
  // the ESC is neutral and stays there.
  Run(400'000);
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_DISARMED);
  EXPECT_EQ(fake_.esc.pulse_us, 1500);
  const auto telemetry = ReceivedOf(link::MessageType::kTelemetry);
  ASSERT_FALSE(telemetry.empty());
  EXPECT_TRUE(telemetry.back().telemetry.faults & cyclops_link_Fault_FAULT_WATCHDOG_TRIPPED);
}

TEST_F(FirmwareTest, WithABrakeItBrakesWhileFasterThanTheFailSafeRamp) {
  Hello();
  cyclops_link_ParamSet set = cyclops_link_ParamSet_init_zero;
  set.id = cyclops_link_ParamId_PARAM_ESC_BRAKE_US;
  set.value = 1300.0f;
  SendToFirmware(host_.Encode(set));
  Drive(1.0f, 0.0f, true);
  RunMoving(115'000, 1.0f);
  ASSERT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_FAILSAFE);
  // The ramp falls at 2 m/s^2 from 1 m/s while the wheel keeps turning at 1 m/s: brake.
  RunMoving(50'000, 1.0f);
  EXPECT_EQ(fake_.esc.pulse_us, 1300);
  // Slower than the ramp: coast.
  RunMoving(50'000, 0.3f);
  EXPECT_LT(firmware_.speed_mps(), firmware_.gate().speed_target_mps());
  EXPECT_EQ(fake_.esc.pulse_us, 1500);
}

TEST_F(FirmwareTest, EstopGoesNeutralAtOnceAndLatches) {
  Hello();
  Drive(1.0f, 0.0f, true);
  Run(20'000);
  Drive(1.0f, 0.0f, false, true);
  Run(10'000);
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_ESTOP);
  EXPECT_EQ(fake_.esc.pulse_us, 1500);
  Drive(1.0f, 0.0f, true);
  Run(10'000);
  EXPECT_EQ(fake_.esc.pulse_us, 1500);
  Drive(0.0f, 0.0f, false, false, true);
  Run(10'000);
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_DISARMED);
}

TEST_F(FirmwareTest, SendsTelemetryAtItsPeriodAndTheCountersInHeartbeats) {
  Hello();
  Drive(0.5f, 0.0f, true);
  Run(400'000);
  std::vector<link::AnyMessage> telemetry;
  std::vector<link::AnyMessage> heartbeats;
  for (const auto& m : Received()) {
    if (m.type == link::MessageType::kTelemetry) {
      telemetry.push_back(m);
    } else if (m.type == link::MessageType::kHeartbeat) {
      heartbeats.push_back(m);
    }
  }
  EXPECT_GE(telemetry.size(), 19u);
  EXPECT_LE(telemetry.size(), 21u);
  EXPECT_EQ(telemetry.back().telemetry.last_command_sequence, 1u);
  for (std::size_t i = 1; i < telemetry.size(); ++i) {
    EXPECT_EQ(telemetry[i].telemetry.sequence, telemetry[i - 1].telemetry.sequence + 1);
  }
  ASSERT_EQ(heartbeats.size(), 2u);  // 5 Hz, the first with the counters (1 Hz)
  EXPECT_TRUE(heartbeats.front().heartbeat.has_link);
  EXPECT_EQ(heartbeats.front().heartbeat.link.frames_ok, 2u);
  EXPECT_FALSE(heartbeats.back().heartbeat.has_link);
}

TEST_F(FirmwareTest, ReportsAHostThatFellSilent) {
  Hello();
  Run(500'000);
  auto telemetry = ReceivedOf(link::MessageType::kTelemetry);
  EXPECT_FALSE(telemetry.back().telemetry.faults & cyclops_link_Fault_FAULT_HOST_SILENT);
  Run(600'000);
  telemetry = ReceivedOf(link::MessageType::kTelemetry);
  EXPECT_TRUE(telemetry.back().telemetry.faults & cyclops_link_Fault_FAULT_HOST_SILENT);
}

TEST_F(FirmwareTest, SetsAndReportsParameters) {
  Hello();
  cyclops_link_ParamSet set = cyclops_link_ParamSet_init_zero;
  set.request_id = 7;
  set.id = cyclops_link_ParamId_PARAM_SPEED_KP;
  set.value = 1.25f;
  SendToFirmware(host_.Encode(set));
  set.request_id = 8;
  set.value = -3.0f;
  SendToFirmware(host_.Encode(set));
  Run(0);
  const auto replies = ReceivedOf(link::MessageType::kParamValue);
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_EQ(replies[0].param_value.request_id, 7u);
  EXPECT_EQ(replies[0].param_value.status, cyclops_link_ParamStatus_PARAM_STATUS_OK);
  EXPECT_FLOAT_EQ(replies[0].param_value.value, 1.25f);
  EXPECT_EQ(replies[1].param_value.status, cyclops_link_ParamStatus_PARAM_STATUS_OUT_OF_RANGE);
  EXPECT_FLOAT_EQ(replies[1].param_value.value, 1.25f);
  EXPECT_FLOAT_EQ(firmware_.params().speed_kp, 1.25f);
}

TEST_F(FirmwareTest, SavesParametersAndBootsWithThem) {
  Hello();
  cyclops_link_ParamSet set = cyclops_link_ParamSet_init_zero;
  set.id = cyclops_link_ParamId_PARAM_SERVO_CENTER_US;
  set.value = 1530.0f;
  SendToFirmware(host_.Encode(set));
  cyclops_link_ParamSave save = cyclops_link_ParamSave_init_zero;
  save.request_id = 5;
  SendToFirmware(host_.Encode(save));
  Run(0);
  const auto replies = ReceivedOf(link::MessageType::kParamValue);
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_EQ(replies[1].param_value.request_id, 5u);
  EXPECT_EQ(replies[1].param_value.status, cyclops_link_ParamStatus_PARAM_STATUS_OK);

  // A reset: a new firmware on the same store starts with the saved centre.
  testing::FakeBoard after_reset;
  ASSERT_TRUE(after_reset.param_store.ram.Write(fake_.param_store.ram.stored()));
  Firmware rebooted(after_reset.board(), Params::ForTruck(1), "test-build");
  EXPECT_EQ(rebooted.param_load(), ParamLoad::kLoaded);
  EXPECT_FLOAT_EQ(rebooted.params().servo_center_us, 1530.0f);
  EXPECT_EQ(after_reset.servo.pulse_us, 1530);
}

TEST_F(FirmwareTest, RefusesToSaveWhileDriving) {
  Hello();
  Drive(1.0f, 0.0f, true);
  cyclops_link_ParamSave save = cyclops_link_ParamSave_init_zero;
  SendToFirmware(host_.Encode(save));
  Run(15'000);
  const auto replies = ReceivedOf(link::MessageType::kParamValue);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].param_value.status, cyclops_link_ParamStatus_PARAM_STATUS_BUSY);
  EXPECT_EQ(fake_.param_store.writes, 0u);
}

TEST_F(FirmwareTest, ReportsAFailedStoreWrite) {
  Hello();
  fake_.param_store.fail_writes = true;
  cyclops_link_ParamSave save = cyclops_link_ParamSave_init_zero;
  SendToFirmware(host_.Encode(save));
  Run(30'000);
  const auto replies = ReceivedOf(link::MessageType::kParamValue);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].param_value.status, cyclops_link_ParamStatus_PARAM_STATUS_STORE_FAILED);
  SendToFirmware(host_.Encode(cyclops_link_Heartbeat{}));
  Run(30'000);
  const auto telemetry = ReceivedOf(link::MessageType::kTelemetry);
  ASSERT_FALSE(telemetry.empty());
  EXPECT_TRUE(telemetry.back().telemetry.faults & cyclops_link_Fault_FAULT_PARAM_STORE);
}

TEST(FirmwareBoot, ACorruptStoreMeansDefaultsAndAFault) {
  testing::FakeBoard fake;
  const std::vector<std::uint8_t> garbage(64, 0x5A);
  ASSERT_TRUE(fake.param_store.ram.Write(garbage));
  Firmware firmware(fake.board(), Params::ForTruck(0), "test");
  EXPECT_EQ(firmware.param_load(), ParamLoad::kCorrupt);
  EXPECT_FLOAT_EQ(firmware.params().speed_kp, 0.8f);
}

TEST_F(FirmwareTest, BrakesForTheConfiguredTimeOnAnEstop) {
  Hello();
  for (const auto& [id, value] : {std::pair{cyclops_link_ParamId_PARAM_ESC_BRAKE_US, 1300.0f},
                                  std::pair{cyclops_link_ParamId_PARAM_ESTOP_BRAKE_MS, 200.0f}}) {
    cyclops_link_ParamSet set = cyclops_link_ParamSet_init_zero;
    set.id = id;
    set.value = value;
    SendToFirmware(host_.Encode(set));
  }
  Drive(1.0f, 0.0f, true);
  Run(20'000);
  Drive(1.0f, 0.0f, false, true);
  Run(20'000);
  EXPECT_EQ(firmware_.gate().mode(), cyclops_link_Mode_MODE_ESTOP);
  EXPECT_EQ(fake_.esc.pulse_us, 1300);
  Run(200'000);
  EXPECT_EQ(fake_.esc.pulse_us, 1500);
}

TEST_F(FirmwareTest, FeedsTheWatchdogOnlyFromTicksThatRanOnSchedule) {
  Run(100'000);
  const std::uint32_t kicks = fake_.watchdog.kicks;
  EXPECT_GE(kicks, 9u);
  EXPECT_LE(kicks, 11u);
  EXPECT_EQ(firmware_.watchdog_kicks_withheld(), 0u);
  // The loop stalls for five periods: the late tick runs but does not feed the watchdog.
  fake_.clock.now_us += 50'000;
  Run(0);
  EXPECT_EQ(firmware_.watchdog_kicks_withheld(), 1u);
  EXPECT_EQ(fake_.watchdog.kicks, kicks);
  Run(20'000);
  EXPECT_GT(fake_.watchdog.kicks, kicks);
}

TEST_F(FirmwareTest, DumpsEveryParameterEvenThroughASmallTransmitRing) {
  fake_.link.tx_capacity = 600;
  cyclops_link_ParamGet get = cyclops_link_ParamGet_init_zero;
  get.request_id = 3;
  get.all = true;
  SendToFirmware(host_.Encode(get));
  std::vector<link::AnyMessage> replies;
  for (int i = 0; i < 50; ++i) {
    Run(1'000);
    for (const auto& m : ReceivedOf(link::MessageType::kParamValue)) {
      replies.push_back(m);
    }
  }
  ASSERT_EQ(replies.size(), ParamSpecs().size());
  for (std::size_t i = 0; i < replies.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(replies[i].param_value.id), i + 1);
    EXPECT_EQ(replies[i].param_value.request_id, 3u);
  }
}

TEST_F(FirmwareTest, CountsWhatItCannotSendInsteadOfSendingHalfFrames) {
  fake_.link.tx_capacity = 0;
  Run(100'000);
  EXPECT_GT(firmware_.link_counters().tx_overflows, 0u);
  EXPECT_TRUE(fake_.link.tx.empty());
}

TEST_F(FirmwareTest, CountsMessagesAFirmwareDoesNotAccept) {
  const cyclops_link_Telemetry t = cyclops_link_Telemetry_init_zero;
  SendToFirmware(host_.Encode(t));
  Run(0);
  EXPECT_EQ(firmware_.link_counters().unknown_types, 1u);
}

TEST_F(FirmwareTest, CountsAMissedTickAsAnOverrun) {
  Run(20'000);
  fake_.clock.now_us += 50'000;  // the main loop stalled for five periods
  Run(0);
  EXPECT_EQ(firmware_.loop_overruns(), 1u);
}

}  // namespace
}  // namespace cyclops::fw
