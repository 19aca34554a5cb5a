// Firmware in the loop: the cross-built firmware image (the OpenCR's core, built with its
// Cortex-M7 flags) runs on QEMU's mps2-an500, its UART0 on a pty, and the Jetson's link talks
// to it through libserialport (with the test shim for ptys), as it would to a truck.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "cyclops/comms/opencr_link.hpp"
#include "cyclops/drivers/serial_port.hpp"
#include "cyclops/link/endpoint.hpp"
#include "qemu_machine.hpp"

namespace cyclops {
namespace {

using std::chrono::milliseconds;

class FirmwareInTheLoop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    machine_ = std::make_unique<fil::QemuMachine>(CYCLOPS_FW_QEMU_IMAGE);
    drivers::SerialOptions options;
    options.write_timeout = milliseconds(2000);
    auto port = drivers::SerialPort::Open(machine_->pty(), options);
    ASSERT_TRUE(port.ok()) << port.status().message();
    port_ = std::move(port).value();
    link_ = std::make_unique<comms::OpencrLink>(*port_, clock_);
  }
  static void TearDownTestSuite() {
    link_.reset();
    port_.reset();
    machine_.reset();
  }

  template <class Done>
  static bool PollUntil(milliseconds timeout, Done&& done, bool drive = false, float speed = 0,
                        float steering_rad = 0) {
    const TimePoint end = clock_.Now() + timeout;
    while (clock_.Now() < end) {
      if (drive) {
        link_->SetDriveSetpoint(speed, steering_rad);
      }
      link_->Poll(milliseconds(2));
      if (done()) {
        return true;
      }
    }
    return false;
  }

  static bool Connect() {
    // QEMU drops guest output for about a second after the pty opens; the link repeats Hello.
    return PollUntil(milliseconds(5000),
                     [] { return link_->state() == comms::LinkState::kConnected; });
  }

  static inline SteadyClock clock_;
  static inline std::unique_ptr<fil::QemuMachine> machine_;
  static inline std::unique_ptr<drivers::SerialPort> port_;
  static inline std::unique_ptr<comms::OpencrLink> link_;
};

TEST_F(FirmwareInTheLoop, BootsAndAnswersHelloWithTheSameSchema) {
  ASSERT_TRUE(Connect()) << link_->status_message();
  ASSERT_TRUE(link_->firmware().has_value());
  EXPECT_EQ(link_->firmware()->schema_hash, link::kSchemaHash);
  EXPECT_EQ(link_->firmware()->protocol_version, link::kProtocolVersion);
  EXPECT_EQ(link_->firmware()->reset_cause, cyclops_link_ResetCause_RESET_CAUSE_POWER_ON);
}

TEST_F(FirmwareInTheLoop, TheOnTargetPlantReachesTheCommandedSpeed) {
  ASSERT_TRUE(Connect());
  ASSERT_TRUE(link_->Arm());
  const float target = 1.0f;
  PollUntil(
      milliseconds(4000), [] { return false; }, true, target);
  ASSERT_TRUE(link_->telemetry().has_value());
  const cyclops_link_Telemetry& t = link_->telemetry()->message;
  EXPECT_EQ(t.mode, cyclops_link_Mode_MODE_ARMED);
  EXPECT_NEAR(t.speed_mps, target, 0.03f * target);
  EXPECT_GT(t.esc_pulse_us, 1650u);
}

TEST_F(FirmwareInTheLoop, TheCommandWatchdogTripsWithin100MsOfEmulatedTime) {
  ASSERT_TRUE(Connect());
  link_->Arm();
  PollUntil(
      milliseconds(500), [] { return false; }, true, 0.8f);
  ASSERT_EQ(link_->telemetry()->message.mode, cyclops_link_Mode_MODE_ARMED);
  link_->ReleaseDrive();
  std::optional<cyclops_link_Telemetry> first_failsafe;
  link_->set_telemetry_handler([&](const comms::TelemetrySample& s) {
    if (!first_failsafe && s.message.mode == cyclops_link_Mode_MODE_FAILSAFE) {
      first_failsafe = s.message;
    }
  });
  ASSERT_TRUE(PollUntil(milliseconds(1000), [&] { return first_failsafe.has_value(); }));
  link_->set_telemetry_handler(nullptr);
  // Measured by the firmware's own clock: at most the timeout, one control tick, and the
  // telemetry period between the trip and the frame that reports it.
  EXPECT_GE(first_failsafe->last_command_age_us, 100'000u);
  EXPECT_LE(first_failsafe->last_command_age_us, 100'000u + 10'000u + 20'000u);
  EXPECT_TRUE(first_failsafe->faults & cyclops_link_Fault_FAULT_COMMAND_TIMEOUT);
  EXPECT_EQ(first_failsafe->esc_pulse_us, 1500u);  // the throttle is cut at the trip
  ASSERT_TRUE(PollUntil(milliseconds(1000), [] {
    return link_->telemetry()->message.mode == cyclops_link_Mode_MODE_DISARMED;
  }));
  EXPECT_EQ(link_->telemetry()->message.esc_pulse_us, 1500u);
}

// A stop cuts propulsion, never steering: the coasting truck keeps its wheels' angle until the
// firmware's encoder says it stands, and only then centres them.
struct StopTrace {
  bool steered_while_rolling = true;  // every report while rolling had the wheels turned
  bool throttle_cut = true;           // every report after the stop had the ESC at neutral
  int rolling_reports = 0;
  float centred_at_mps = -1.0f;  // the speed of the first report with the wheels centred
};

TEST_F(FirmwareInTheLoop, AnEstopCoastsTheTruckOnTheHostsSteeringAndCentresItAtStandstill) {
  ASSERT_TRUE(Connect());
  ASSERT_TRUE(link_->Arm());
  const float steering = 0.2f;
  PollUntil(
      milliseconds(2500), [] { return false; }, true, 1.0f, steering);
  ASSERT_EQ(link_->telemetry()->message.mode, cyclops_link_Mode_MODE_ARMED);
  ASSERT_GT(link_->telemetry()->message.speed_mps, 0.9f);
  link_->EmergencyStop();
  StopTrace trace;
  link_->set_telemetry_handler([&](const comms::TelemetrySample& s) {
    const cyclops_link_Telemetry& t = s.message;
    if (t.mode != cyclops_link_Mode_MODE_ESTOP) {
      return;
    }
    trace.throttle_cut = trace.throttle_cut && t.esc_pulse_us == 1500u;
    if (t.speed_mps > 0.05f) {
      ++trace.rolling_reports;
      trace.steered_while_rolling =
          trace.steered_while_rolling && std::fabs(t.steering_rad - steering) < 0.01f;
    } else if (trace.centred_at_mps < 0.0f && std::fabs(t.steering_rad) < 1e-3f) {
      trace.centred_at_mps = t.speed_mps;
    }
  });
  // The host keeps steering the truck through the stop, as the truck stack does.
  ASSERT_TRUE(PollUntil(
      milliseconds(8000), [&] { return trace.centred_at_mps >= 0.0f; }, true, 0.0f, steering));
  link_->set_telemetry_handler(nullptr);
  EXPECT_TRUE(trace.throttle_cut);
  EXPECT_TRUE(trace.steered_while_rolling);
  EXPECT_GT(trace.rolling_reports, 20);  // a second of coasting, at 50 reports a second
  EXPECT_LE(trace.centred_at_mps, 0.03f);
  EXPECT_EQ(link_->telemetry()->message.mode, cyclops_link_Mode_MODE_ESTOP);
  link_->ClearEmergencyStop();
  ASSERT_TRUE(PollUntil(milliseconds(1000), [] {
    return link_->telemetry()->message.mode == cyclops_link_Mode_MODE_DISARMED;
  }));
}

TEST_F(FirmwareInTheLoop, AHostThatFallsSilentLeavesTheWheelsAtTheirAngleUntilTheTruckStands) {
  ASSERT_TRUE(Connect());
  ASSERT_TRUE(link_->Arm());
  const float steering = -0.15f;
  PollUntil(
      milliseconds(2500), [] { return false; }, true, 1.0f, steering);
  ASSERT_EQ(link_->telemetry()->message.mode, cyclops_link_Mode_MODE_ARMED);
  link_->ReleaseDrive();
  StopTrace trace;
  bool disarmed_while_rolling = false;
  link_->set_telemetry_handler([&](const comms::TelemetrySample& s) {
    const cyclops_link_Telemetry& t = s.message;
    if (t.mode == cyclops_link_Mode_MODE_ARMED) {
      return;
    }
    trace.throttle_cut = trace.throttle_cut && t.esc_pulse_us == 1500u;
    if (t.speed_mps > 0.05f) {
      ++trace.rolling_reports;
      trace.steered_while_rolling =
          trace.steered_while_rolling && std::fabs(t.steering_rad - steering) < 0.01f;
      disarmed_while_rolling |= t.mode == cyclops_link_Mode_MODE_DISARMED;
    } else if (trace.centred_at_mps < 0.0f && std::fabs(t.steering_rad) < 1e-3f) {
      trace.centred_at_mps = t.speed_mps;
    }
  });
  ASSERT_TRUE(PollUntil(milliseconds(8000), [&] { return trace.centred_at_mps >= 0.0f; }));
  link_->set_telemetry_handler(nullptr);
  EXPECT_TRUE(trace.throttle_cut);
  EXPECT_TRUE(trace.steered_while_rolling);
  EXPECT_TRUE(disarmed_while_rolling);  // the disarm timeout comes long before standstill
  EXPECT_LE(trace.centred_at_mps, 0.03f);
}

// 10,000 corrupted and hostile frames, in a session but never armed. The host runs the same
// decoder (built for x86-64) over the same bytes to predict what the firmware (built for the
// Cortex-M7) must count; no frame may move the truck.
TEST_F(FirmwareInTheLoop, SurvivesTenThousandBadFramesAndCountsThemExactly) {
  ASSERT_TRUE(Connect());
  std::mt19937 rng(4242);
  link::Endpoint sender;
  link::Endpoint predictor;
  std::uint32_t predicted_commands = 0;
  std::vector<std::uint8_t> burst = {0x00};
  auto add = [&](std::vector<std::uint8_t> bytes) {
    // Never a frame that could arm: the predictor sees every frame first.
    bool arms = false;
    predictor.Receive(bytes, [&](const link::AnyMessage& m) {
      if (m.type == link::MessageType::kDriveCommand) {
        ++predicted_commands;
        arms |= m.drive_command.arm || m.drive_command.clear_estop || m.drive_command.estop;
      }
    });
    ASSERT_FALSE(arms);
    burst.insert(burst.end(), bytes.begin(), bytes.end());
  };
  auto frame = [&](std::uint8_t version, std::uint8_t type, std::uint8_t flags,
                   std::vector<std::uint8_t> payload) {
    std::vector<std::uint8_t> out(framing::kMaxEncodedFrameSize);
    out.resize(framing::EncodeFrame({version, type, static_cast<std::uint16_t>(rng()), flags},
                                    payload, out));
    return out;
  };
  for (int i = 0; i < 10'000; ++i) {
    cyclops_link_DriveCommand c = cyclops_link_DriveCommand_init_zero;
    c.sequence = static_cast<std::uint32_t>(rng());
    c.speed_ref_mps = 1.0f;
    const auto valid = sender.Encode(c);
    std::vector<std::uint8_t> f(valid.begin(), valid.end());
    switch (i % 8) {
      case 0: {  // one bit flipped anywhere but the delimiter
        const std::size_t bit = rng() % ((f.size() - 1) * 8);
        f[bit / 8] = static_cast<std::uint8_t>(f[bit / 8] ^ (1u << (bit % 8)));
        break;
      }
      case 1:  // cut short
        f.resize(1 + rng() % (f.size() - 2));
        f.push_back(0x00);
        break;
      case 2: {  // line noise
        f.assign(1 + rng() % 40, 0);
        for (auto& b : f) {
          b = static_cast<std::uint8_t>(rng());
        }
        f.push_back(0x00);
        break;
      }
      case 3:
        f = frame(2, 1, 0, {0x08, 0x01});  // another wire version
        break;
      case 4:
        f = frame(1, 77, 0, {0x08, 0x01});  // no such message type
        break;
      case 5:
        f = frame(1, 1, 0x04, {0x08, 0x01});  // a reserved flag
        break;
      case 6:
        f = frame(1, 1, 0, {0x08, 0xFF, 0xFF});  // a DriveCommand nanopb refuses
        break;
      case 7:  // a well-formed command the gate refuses: not finite, and not armed anyway
        c.speed_ref_mps = std::nanf("");
        const auto bad = sender.Encode(c);
        f.assign(bad.begin(), bad.end());
        break;
    }
    add(f);
  }
  std::vector<std::uint8_t> oversize(400, 0x42);
  oversize.push_back(0x00);
  add(oversize);
  add({0x00});

  auto remote = [] { return link_->remote_counters().value_or(cyclops_link_LinkCounters{}); };
  ASSERT_TRUE(PollUntil(milliseconds(2500), [&] { return link_->remote_counters().has_value(); }));
  const cyclops_link_LinkCounters before = remote();
  // Write it in pieces that end on a delimiter, keeping the link alive in between: its own
  // frames must fall between the burst's, not into them.
  for (std::size_t offset = 0; offset < burst.size();) {
    std::size_t end = std::min(offset + 512, burst.size());
    while (end < burst.size() && burst[end - 1] != framing::kDelimiter) {
      ++end;
    }
    ASSERT_TRUE(port_->Write(std::span(burst).subspan(offset, end - offset)).ok());
    offset = end;
    link_->Poll();
  }
  // The firmware drains the bytes at emulator speed; wait until its error counters (which the
  // link's own heartbeats do not move) stand still across a counters report (1 Hz).
  auto errors = [](const cyclops_link_LinkCounters& c) {
    return std::vector<std::uint32_t>{c.crc_errors,    c.cobs_errors,      c.oversize_frames,
                                      c.runt_frames,   c.unknown_versions, c.reserved_flags,
                                      c.unknown_types, c.decode_errors,    c.commands_rejected};
  };
  cyclops_link_LinkCounters after = remote();
  for (int i = 0; i < 60; ++i) {
    PollUntil(milliseconds(1200), [] { return false; });
    const cyclops_link_LinkCounters now = remote();
    if (errors(now) == errors(after) && errors(now) != errors(before)) {
      break;
    }
    after = now;
  }

  const cyclops_link_LinkCounters expected = predictor.counters();
  EXPECT_EQ(after.crc_errors - before.crc_errors, expected.crc_errors);
  EXPECT_EQ(after.cobs_errors - before.cobs_errors, expected.cobs_errors);
  EXPECT_EQ(after.oversize_frames - before.oversize_frames, expected.oversize_frames);
  EXPECT_EQ(after.runt_frames - before.runt_frames, expected.runt_frames);
  EXPECT_EQ(after.unknown_versions - before.unknown_versions, expected.unknown_versions);
  EXPECT_EQ(after.reserved_flags - before.reserved_flags, expected.reserved_flags);
  EXPECT_EQ(after.unknown_types - before.unknown_types, expected.unknown_types);
  EXPECT_EQ(after.decode_errors - before.decode_errors, expected.decode_errors);
  EXPECT_EQ(after.commands_rejected - before.commands_rejected, predicted_commands);
  EXPECT_GT(expected.crc_errors, 1000u);
  // Still running, never moved.
  PollUntil(milliseconds(100), [] { return false; });
  EXPECT_EQ(link_->state(), comms::LinkState::kConnected) << link_->status_message();
  EXPECT_EQ(link_->telemetry()->message.mode, cyclops_link_Mode_MODE_DISARMED);
  EXPECT_EQ(link_->telemetry()->message.esc_pulse_us, 1500u);
  EXPECT_EQ(link_->telemetry()->message.servo_pulse_us, 1480u);
}

}  // namespace
}  // namespace cyclops
