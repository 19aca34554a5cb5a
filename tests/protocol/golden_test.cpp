// Golden frames: fixed messages whose encoded frames are committed as hex in golden/. Each test
// (1) encodes the message and requires the committed bytes, so the wire format cannot drift by
// accident, (2) decodes the bytes with the shared codec and checks every field, and (3) feeds
// them to the session of the end that receives them (the firmware core or the Jetson link) and
// checks the effect. Regenerate after an intended schema change with CYCLOPS_UPDATE_GOLDEN=1.

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cyclops/common/memory_stream.hpp"
#include "cyclops/comms/opencr_link.hpp"
#include "cyclops/fw/firmware.hpp"
#include "cyclops/fw/testing/fake_board.hpp"
#include "cyclops/link/endpoint.hpp"

namespace cyclops {
namespace {

std::string GoldenPath(const std::string& name) {
  return std::string(CYCLOPS_GOLDEN_DIR) + "/" + name + ".hex";
}

std::string ToHex(std::span<const std::uint8_t> bytes) {
  std::ostringstream out;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    char byte[4];
    std::snprintf(byte, sizeof byte, "%02x", bytes[i]);
    out << byte << ((i + 1) % 16 == 0 || i + 1 == bytes.size() ? "\n" : " ");
  }
  return out.str();
}

std::vector<std::uint8_t> FromHex(const std::string& text) {
  std::vector<std::uint8_t> bytes;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    std::istringstream words(line);
    std::string word;
    while (words >> word) {
      bytes.push_back(static_cast<std::uint8_t>(std::stoul(word, nullptr, 16)));
    }
  }
  return bytes;
}

// Returns the committed frame, after checking that `encoded` equals it (or writing it).
std::vector<std::uint8_t> Golden(const std::string& name, const std::string& description,
                                 std::span<const std::uint8_t> encoded) {
  const std::string path = GoldenPath(name);
  if (std::getenv("CYCLOPS_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(path) << "# " << description << "\n" << ToHex(encoded);
  }
  std::ifstream file(path);
  EXPECT_TRUE(file.good()) << path << " missing; run with CYCLOPS_UPDATE_GOLDEN=1";
  std::stringstream text;
  text << file.rdbuf();
  const std::vector<std::uint8_t> golden = FromHex(text.str());
  EXPECT_EQ(ToHex(encoded), ToHex(golden)) << name << ": the encoding changed";
  return golden;
}

link::AnyMessage DecodeOne(const std::vector<std::uint8_t>& frame) {
  link::Endpoint endpoint;
  std::vector<link::AnyMessage> got;
  endpoint.Receive(frame, [&](const link::AnyMessage& m) { got.push_back(m); });
  EXPECT_EQ(got.size(), 1u);
  return got.empty() ? link::AnyMessage{} : got[0];
}

// An endpoint whose next frame carries `sequence`, so goldens have non-trivial headers.
struct Sender {
  explicit Sender(int frames_before) {
    const cyclops_link_Heartbeat beat = cyclops_link_Heartbeat_init_zero;
    for (int i = 0; i < frames_before; ++i) {
      endpoint.Encode(beat);
    }
  }
  link::Endpoint endpoint;
};

cyclops_link_Hello HostHello() {
  cyclops_link_Hello h = cyclops_link_Hello_init_zero;
  h.protocol_version = link::kProtocolVersion;
  h.schema_hash = link::kSchemaHash;
  std::strcpy(h.build_id, "v0.1.0-golden");
  h.truck_id = 1;
  h.role = cyclops_link_Role_ROLE_HOST;
  h.uptime_ms = 123456;
  h.session_id = 0xC0FFEE01u;
  return h;
}

// Firmware side: the firmware core on fake hardware.
struct FirmwareSide {
  FirmwareSide() : firmware(fake.board(), fw::Params::ForTruck(1), "golden") {}
  void Feed(const std::vector<std::uint8_t>& frame) {
    fake.link.Inject(frame);
    firmware.Poll();
  }
  void OpenSession() {
    Sender host(0);
    const auto frame = host.endpoint.EncodeAfterDelimiter(HostHello());
    Feed(std::vector<std::uint8_t>(frame.begin(), frame.end()));
  }
  std::vector<link::AnyMessage> Replies() {
    link::Endpoint jetson;
    std::vector<link::AnyMessage> out;
    jetson.Receive(fake.link.tx, [&](const link::AnyMessage& m) { out.push_back(m); });
    fake.link.tx.clear();
    return out;
  }
  fw::testing::FakeBoard fake;
  fw::Firmware firmware;
};

TEST(Golden, HostHello) {
  Sender s(0);
  const auto frame =
      Golden("hello_host", "Hello, Jetson -> firmware: protocol 1, truck 1, session 0xc0ffee01",
             s.endpoint.EncodeAfterDelimiter(HostHello()));
  const link::AnyMessage m = DecodeOne(frame);
  ASSERT_EQ(m.type, link::MessageType::kHello);
  EXPECT_EQ(m.hello.role, cyclops_link_Role_ROLE_HOST);
  EXPECT_EQ(m.hello.schema_hash, link::kSchemaHash);
  EXPECT_EQ(m.hello.session_id, 0xC0FFEE01u);
  EXPECT_STREQ(m.hello.build_id, "v0.1.0-golden");

  FirmwareSide fw;
  fw.Feed(frame);
  EXPECT_TRUE(fw.firmware.session_open());
  bool answered = false;
  for (const auto& r : fw.Replies()) {
    answered |= r.type == link::MessageType::kHello && r.hello.session_id == 0xC0FFEE01u;
  }
  EXPECT_TRUE(answered);
}

TEST(Golden, FirmwareBootHello) {
  cyclops_link_Hello h = cyclops_link_Hello_init_zero;
  h.protocol_version = link::kProtocolVersion;
  h.schema_hash = link::kSchemaHash;
  std::strcpy(h.build_id, "v0.1.0-golden");
  h.truck_id = 2;
  h.role = cyclops_link_Role_ROLE_FIRMWARE;
  h.reset_cause = cyclops_link_ResetCause_RESET_CAUSE_PIN;
  h.uptime_ms = 5;
  Sender s(0);
  const auto frame = Golden("hello_firmware",
                            "Hello, firmware -> Jetson at boot: truck 2, reset by pin, session 0",
                            s.endpoint.EncodeAfterDelimiter(h));
  const link::AnyMessage m = DecodeOne(frame);
  ASSERT_EQ(m.type, link::MessageType::kHello);
  EXPECT_EQ(m.hello.truck_id, 2u);
  EXPECT_EQ(m.hello.reset_cause, cyclops_link_ResetCause_RESET_CAUSE_PIN);

  ManualClock clock;
  MemoryStream stream;
  comms::OpencrLink link(stream, clock);
  stream.Feed(frame);
  link.Poll();
  ASSERT_TRUE(link.firmware().has_value());
  EXPECT_EQ(link.firmware()->truck_id, 2u);
  EXPECT_EQ(link.firmware()->build_id, "v0.1.0-golden");
  EXPECT_EQ(link.state(), comms::LinkState::kConnecting);  // a boot announcement, not an answer
}

TEST(Golden, DriveCommandThatArms) {
  cyclops_link_DriveCommand c = cyclops_link_DriveCommand_init_zero;
  c.sequence = 1;
  c.speed_ref_mps = 0.8f;
  c.steering_rad = -0.05f;
  c.arm = true;
  Sender s(3);
  const auto frame =
      Golden("drive_arm", "DriveCommand, header sequence 3: sequence 1, 0.8 m/s, -0.05 rad, arm",
             s.endpoint.Encode(c));
  const link::AnyMessage m = DecodeOne(frame);
  ASSERT_EQ(m.type, link::MessageType::kDriveCommand);
  EXPECT_EQ(m.sequence, 3);
  EXPECT_EQ(m.drive_command.sequence, 1u);
  EXPECT_FLOAT_EQ(m.drive_command.speed_ref_mps, 0.8f);
  EXPECT_FLOAT_EQ(m.drive_command.steering_rad, -0.05f);
  EXPECT_TRUE(m.drive_command.arm);

  FirmwareSide fw;
  fw.OpenSession();
  fw.Feed(frame);
  EXPECT_EQ(fw.firmware.gate().mode(), cyclops_link_Mode_MODE_ARMED);
  EXPECT_FLOAT_EQ(fw.firmware.gate().speed_target_mps(), 0.8f);
}

TEST(Golden, DriveCommandWithEstop) {
  cyclops_link_DriveCommand c = cyclops_link_DriveCommand_init_zero;
  c.sequence = 0x01020304u;
  c.estop = true;
  Sender s(0xFFFF);
  const auto frame =
      Golden("drive_estop", "DriveCommand, header sequence 0xffff: sequence 0x01020304, e-stop",
             s.endpoint.Encode(c));
  const link::AnyMessage m = DecodeOne(frame);
  EXPECT_EQ(m.sequence, 0xFFFF);
  EXPECT_TRUE(m.drive_command.estop);

  FirmwareSide fw;
  fw.OpenSession();
  fw.Feed(frame);
  EXPECT_EQ(fw.firmware.gate().mode(), cyclops_link_Mode_MODE_ESTOP);
}

TEST(Golden, Heartbeat) {
  cyclops_link_Heartbeat b = cyclops_link_Heartbeat_init_zero;
  b.uptime_ms = 4'000'000'000u;
  b.mode = cyclops_link_Mode_MODE_FAILSAFE;
  b.has_link = true;
  b.link.frames_ok = 1000;
  b.link.crc_errors = 3;
  b.link.sequence_lost = 2;
  Sender s(0x1234);
  const auto frame = Golden("heartbeat", "Heartbeat, firmware: uptime 4e9 ms, FAILSAFE, counters",
                            s.endpoint.Encode(b));
  const link::AnyMessage m = DecodeOne(frame);
  EXPECT_EQ(m.heartbeat.uptime_ms, 4'000'000'000u);
  EXPECT_EQ(m.heartbeat.mode, cyclops_link_Mode_MODE_FAILSAFE);
  EXPECT_EQ(m.heartbeat.link.crc_errors, 3u);
  // Both ends accept a heartbeat without complaint.
  FirmwareSide fw;
  fw.Feed(frame);
  EXPECT_EQ(fw.firmware.link_counters().unknown_types, 0u);
  EXPECT_EQ(fw.firmware.link_counters().frames_ok, 1u);
}

TEST(Golden, Telemetry) {
  cyclops_link_Telemetry t = cyclops_link_Telemetry_init_zero;
  t.sequence = 99;
  t.mcu_time_us = 12'345'678'901ull;
  t.mode = cyclops_link_Mode_MODE_ARMED;
  t.faults = cyclops_link_Fault_FAULT_LOOP_OVERRUN;
  t.speed_mps = 1.0f;
  t.encoder_count = -42;
  t.speed_ref_mps = 1.2f;
  t.ff_term_mps = 1.2f;
  t.p_term_mps = 0.16f;
  t.i_term_mps = 0.05f;
  t.aw_term_mps = -0.001f;
  t.command_mps = 1.409f;
  t.esc_pulse_us = 1731;
  t.servo_pulse_us = 1540;
  t.steering_rad = 0.0873f;
  t.last_command_sequence = 98;
  t.last_command_age_us = 4500;
  t.loop_overruns = 1;
  Sender s(7);
  const auto frame =
      Golden("telemetry", "Telemetry: ARMED at 1.0 m/s, esc 1731 us, servo 1540 us, ack 98",
             s.endpoint.Encode(t));
  const link::AnyMessage m = DecodeOne(frame);
  ASSERT_EQ(m.type, link::MessageType::kTelemetry);
  EXPECT_EQ(m.telemetry.mcu_time_us, 12'345'678'901ull);
  EXPECT_EQ(m.telemetry.encoder_count, -42);
  EXPECT_FLOAT_EQ(m.telemetry.aw_term_mps, -0.001f);
  EXPECT_EQ(m.telemetry.esc_pulse_us, 1731u);
  // The Jetson link (once connected) keeps it as the latest sample.
  ManualClock clock;
  MemoryStream stream;
  comms::OpencrLink link(stream, clock);
  FirmwareSide fw;
  for (int i = 0; i < 5 && link.state() != comms::LinkState::kConnected; ++i) {
    link.Poll();
    fw.fake.link.Inject(stream.written);
    stream.written.clear();
    fw.firmware.Poll();
    stream.Feed(fw.fake.link.tx);
    fw.fake.link.tx.clear();
  }
  ASSERT_EQ(link.state(), comms::LinkState::kConnected);
  stream.Feed(frame);
  link.Poll();
  ASSERT_TRUE(link.telemetry().has_value());
  EXPECT_EQ(link.telemetry()->message.sequence, 99u);
  EXPECT_EQ(link.telemetry()->message.esc_pulse_us, 1731u);
}

TEST(Golden, ParamSetAndGetAll) {
  cyclops_link_ParamSet set = cyclops_link_ParamSet_init_zero;
  set.request_id = 10;
  set.id = cyclops_link_ParamId_PARAM_SPEED_KI_PER_S;
  set.value = 1.5f;
  cyclops_link_ParamGet get = cyclops_link_ParamGet_init_zero;
  get.request_id = 11;
  get.all = true;
  Sender s(20);
  const auto set_frame =
      Golden("param_set", "ParamSet: request 10, speed_ki_per_s = 1.5", s.endpoint.Encode(set));
  const auto get_frame =
      Golden("param_get_all", "ParamGet: request 11, all parameters", s.endpoint.Encode(get));
  EXPECT_EQ(DecodeOne(set_frame).param_set.id, cyclops_link_ParamId_PARAM_SPEED_KI_PER_S);
  EXPECT_TRUE(DecodeOne(get_frame).param_get.all);

  FirmwareSide fw;
  fw.OpenSession();
  fw.Replies();
  fw.Feed(set_frame);
  fw.Feed(get_frame);
  std::size_t values = 0;
  for (const auto& r : fw.Replies()) {
    values += r.type == link::MessageType::kParamValue ? 1 : 0;
  }
  EXPECT_EQ(values, 1 + fw::ParamSpecs().size());
  EXPECT_FLOAT_EQ(fw.firmware.params().speed_ki_per_s, 1.5f);
}

TEST(Golden, ParamSave) {
  cyclops_link_ParamSave save = cyclops_link_ParamSave_init_zero;
  save.request_id = 12;
  Sender s(21);
  const auto frame = Golden("param_save", "ParamSave: request 12, the parameters in force",
                            s.endpoint.Encode(save));
  EXPECT_EQ(DecodeOne(frame).param_save.request_id, 12u);

  FirmwareSide fw;
  fw.OpenSession();
  fw.Replies();
  fw.Feed(frame);
  const auto replies = fw.Replies();
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].param_value.request_id, 12u);
  EXPECT_EQ(replies[0].param_value.status, cyclops_link_ParamStatus_PARAM_STATUS_OK);
  EXPECT_EQ(fw.fake.param_store.writes, 1u);
}

TEST(Golden, ParamValueAndLog) {
  cyclops_link_ParamValue v = cyclops_link_ParamValue_init_zero;
  v.request_id = 10;
  v.id = cyclops_link_ParamId_PARAM_SPEED_KI_PER_S;
  v.value = 1.5f;
  v.status = cyclops_link_ParamStatus_PARAM_STATUS_OK;
  v.min = 0.0f;
  v.max = 50.0f;
  cyclops_link_Log log = cyclops_link_Log_init_zero;
  log.level = cyclops_link_LogLevel_LOG_LEVEL_WARNING;
  log.uptime_ms = 61000;
  std::strcpy(log.text, "mode MODE_ARMED -> MODE_FAILSAFE: command timeout");
  Sender s(40);
  const auto value_frame =
      Golden("param_value", "ParamValue: request 10, speed_ki_per_s 1.5 OK", s.endpoint.Encode(v));
  const auto log_frame =
      Golden("log", "Log: warning, the command watchdog tripped", s.endpoint.Encode(log));
  EXPECT_FLOAT_EQ(DecodeOne(value_frame).param_value.max, 50.0f);
  EXPECT_STREQ(DecodeOne(log_frame).log.text, log.text);

  ManualClock clock;
  MemoryStream stream;
  comms::OpencrLink link(stream, clock);
  stream.Feed(value_frame);
  stream.Feed(log_frame);
  link.Poll();
  const auto values = link.TakeParamValues(10);
  ASSERT_EQ(values.size(), 1u);
  EXPECT_EQ(values[0].request_id, 10u);
  const auto logs = link.TakeLogs();
  ASSERT_EQ(logs.size(), 1u);
  EXPECT_EQ(logs[0].level, cyclops_link_LogLevel_LOG_LEVEL_WARNING);
}

}  // namespace
}  // namespace cyclops
