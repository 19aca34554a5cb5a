#include "cyclops/comms/opencr_link.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace cyclops::comms {
namespace {

std::string Hex32(std::uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08x", v);
  return text;
}

}  // namespace

const char* ToString(LinkState state) {
  switch (state) {
    case LinkState::kConnecting:
      return "connecting";
    case LinkState::kConnected:
      return "connected";
    case LinkState::kRejected:
      return "rejected";
    case LinkState::kLost:
      return "lost";
  }
  return "unknown";
}

void RoundTrip::Add(Duration d) {
  ++samples;
  last = d;
  min = std::min(min, d);
  max = std::max(max, d);
  total += d;
}

OpencrLink::OpencrLink(ByteStream& stream, const Clock& clock, OpencrLinkConfig config)
    : stream_(stream), clock_(clock), config_(config) {}

void OpencrLink::Poll(std::chrono::milliseconds wait) {
  Receive(wait, clock_.Now());
  const TimePoint now = clock_.Now();
  if (state_ == LinkState::kConnected) {
    const TimePoint last = telemetry_ ? telemetry_->received : connected_at_;
    if (now - last > config_.telemetry_timeout) {
      ++statistics_.link_losses;
      EnterState(LinkState::kLost, "no telemetry from the firmware for " +
                                       std::to_string(config_.telemetry_timeout.count()) + " ms");
    }
  }
  SendDue(now);
}

LinkStatistics OpencrLink::statistics() const {
  LinkStatistics s = statistics_;
  s.local = endpoint_.counters();
  return s;
}

void OpencrLink::Receive(std::chrono::milliseconds wait, TimePoint now) {
  std::array<std::uint8_t, 512> buffer{};
  for (;;) {
    const Result<std::size_t> n = stream_.Read(buffer, wait);
    if (!n.ok()) {
      ++statistics_.stream_errors;
      if (state_ == LinkState::kConnecting || state_ == LinkState::kLost) {
        status_message_ = n.status().message();
      }
      return;
    }
    if (*n == 0) {
      return;
    }
    wait = std::chrono::milliseconds{0};  // drain what is there without waiting again
    now = clock_.Now();
    endpoint_.Receive(std::span(buffer.data(), *n),
                      [&](const link::AnyMessage& message) { OnMessage(message, now); });
  }
}

void OpencrLink::OnMessage(const link::AnyMessage& message, TimePoint now) {
  switch (message.type) {
    case link::MessageType::kHello:
      OnFirmwareHello(message.hello, now);
      return;
    case link::MessageType::kTelemetry:
      OnTelemetry(message.telemetry, now);
      return;
    case link::MessageType::kParamValue:
      if (param_values_.size() == kMaxQueued) {
        param_values_.pop_front();
      }
      param_values_.push_back(message.param_value);
      return;
    case link::MessageType::kLog:
      if (logs_.size() == kMaxQueued) {
        logs_.pop_front();
        ++statistics_.logs_dropped;
      }
      logs_.push_back(message.log);
      return;
    case link::MessageType::kHeartbeat:
      if (state_ == LinkState::kConnected && message.heartbeat.has_link) {
        remote_counters_ = message.heartbeat.link;
      }
      return;
    case link::MessageType::kDriveCommand:
    case link::MessageType::kParamSet:
    case link::MessageType::kParamGet:
    case link::MessageType::kParamSave:
      break;
  }
  endpoint_.CountUnexpectedType();
}

void OpencrLink::OnFirmwareHello(const cyclops_link_Hello& hello, TimePoint now) {
  if (hello.role != cyclops_link_Role_ROLE_FIRMWARE) {
    endpoint_.CountUnexpectedType();
    return;
  }
  FirmwareInfo info;
  info.protocol_version = hello.protocol_version;
  info.schema_hash = hello.schema_hash;
  info.build_id = hello.build_id;
  info.truck_id = hello.truck_id;
  info.reset_cause = hello.reset_cause;
  info.uptime_ms = hello.uptime_ms;
  firmware_ = info;

  if (hello.protocol_version != link::kProtocolVersion || hello.schema_hash != link::kSchemaHash) {
    EnterState(LinkState::kRejected,
               "firmware " + info.build_id + " speaks protocol " +
                   std::to_string(hello.protocol_version) + " schema " + Hex32(hello.schema_hash) +
                   ", this build protocol " + std::to_string(link::kProtocolVersion) + " schema " +
                   Hex32(link::kSchemaHash) + ": flash the OpenCR with a matching build");
    return;
  }
  if (config_.expected_truck_id && hello.truck_id != *config_.expected_truck_id) {
    EnterState(LinkState::kRejected, "firmware reports truck " + std::to_string(hello.truck_id) +
                                         ", this Jetson is truck " +
                                         std::to_string(*config_.expected_truck_id));
    return;
  }
  if (hello.session_id == 0) {
    // The firmware (re)booted and knows nothing of our session. Open a new one; the caller
    // must arm again.
    if (state_ == LinkState::kConnected) {
      ++statistics_.firmware_restarts;
    }
    EnterState(LinkState::kConnecting, std::string("firmware restarted (") +
                                           cyclops_link_ResetCause_name(hello.reset_cause) + ")");
    MaybeSendHello(now);
    return;
  }
  if (hello.session_id != session_id_ || state_ == LinkState::kConnected) {
    return;  // the answer to an earlier Hello, or a repeat
  }
  connected_at_ = now;
  telemetry_.reset();
  EnterState(LinkState::kConnected, "");
}

void OpencrLink::OnTelemetry(const cyclops_link_Telemetry& telemetry, TimePoint now) {
  if (state_ != LinkState::kConnected) {
    return;  // not ours until the handshake completes
  }
  if (telemetry_ && telemetry.mcu_time_us < telemetry_->message.mcu_time_us) {
    // The firmware's clock went back: it restarted, and its boot Hello was lost. It holds no
    // session, so open a new one.
    ++statistics_.firmware_restarts;
    EnterState(LinkState::kConnecting, "firmware restarted (its clock went back)");
    telemetry_.reset();
    MaybeSendHello(now);
    return;
  }
  telemetry_ = TelemetrySample{telemetry, now};
  if (arm_pending_ && telemetry.mode == cyclops_link_Mode_MODE_ARMED) {
    arm_pending_ = false;
  }
  if (clear_estop_pending_ && telemetry.mode != cyclops_link_Mode_MODE_ESTOP) {
    clear_estop_pending_ = false;
  }
  const std::uint32_t acked = telemetry.last_command_sequence;
  if (acked != 0 && static_cast<std::int32_t>(acked - last_acknowledged_) > 0) {
    last_acknowledged_ = acked;
    ++statistics_.commands_acknowledged;
    const Sent& sent = sent_[acked % kSentRing];
    if (sent.sequence == acked && telemetry.last_command_age_us != 0xFFFFFFFFu) {
      const Duration dwell = std::chrono::microseconds(telemetry.last_command_age_us);
      const Duration total = now - sent.at;
      statistics_.round_trip.Add(total > dwell ? total - dwell : Duration{});
    }
  }
  if (on_telemetry_) {
    on_telemetry_(*telemetry_);
  }
}

void OpencrLink::SendDue(TimePoint now) {
  if (state_ == LinkState::kConnecting || state_ == LinkState::kLost) {
    MaybeSendHello(now);
  }
  if (state_ == LinkState::kConnected && now - last_command_sent_ >= config_.command_period) {
    const bool must_send = estop_latched_ || clear_estop_pending_;
    if (must_send || !setpoint_stale()) {
      SendDriveCommand(now);
    }
  }
  if (now - last_heartbeat_sent_ >= config_.heartbeat_period) {
    last_heartbeat_sent_ = now;
    cyclops_link_Heartbeat beat = cyclops_link_Heartbeat_init_zero;
    beat.uptime_ms = static_cast<std::uint32_t>(
        std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count());
    Transmit(endpoint_.Encode(beat));
  }
}

void OpencrLink::MaybeSendHello(TimePoint now) {
  // At most one per retry interval, however often the firmware announces itself.
  if (!last_hello_sent_ || now - *last_hello_sent_ >= config_.hello_retry) {
    SendHello(now);
  }
}

void OpencrLink::SendHello(TimePoint now) {
  // Unique within this link's life, and unlikely to repeat one of a previous process; never 0.
  session_id_ = static_cast<std::uint32_t>(now.time_since_epoch().count()) ^
                (++sessions_opened_ * 0x9E3779B9u);
  session_id_ = session_id_ == 0 ? 1 : session_id_;
  cyclops_link_Hello hello = link::HostHello(session_id_);
  hello.truck_id = config_.expected_truck_id.value_or(0);
  hello.uptime_ms = static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count());
  // A new session at the firmware: numbering restarts on both sides.
  endpoint_.RestartSession();
  last_hello_sent_ = now;
  Transmit(endpoint_.EncodeAfterDelimiter(hello));
}

void OpencrLink::SendDriveCommand(TimePoint now) {
  cyclops_link_DriveCommand command = cyclops_link_DriveCommand_init_zero;
  command.sequence = ++command_sequence_;
  command.estop = estop_latched_;
  command.clear_estop = clear_estop_pending_ && !estop_latched_;
  // An e-stop cuts propulsion but keeps steering the rolling truck; without a fresh setpoint
  // there is no steering to send, and the firmware keeps the wheels' angle.
  const bool fresh = !setpoint_stale();
  command.keep_steering = !fresh;
  if (fresh) {
    command.steering_rad = setpoint_steering_rad_;
    command.stop_path_rad_count = static_cast<pb_size_t>(stop_path_count_);
    std::copy_n(stop_path_rad_.begin(), stop_path_count_, command.stop_path_rad);
    command.stop_path_step_m = stop_path_step_m_;
  }
  if (!estop_latched_ && fresh) {
    command.speed_ref_mps = setpoint_speed_mps_;
    command.arm = arm_pending_;
  }
  last_command_sent_ = now;
  sent_[command.sequence % kSentRing] = Sent{command.sequence, now};
  ++statistics_.commands_sent;
  Transmit(endpoint_.Encode(command));
}

void OpencrLink::Transmit(std::span<const std::uint8_t> frame) {
  const Status status = stream_.Write(frame);
  if (!status.ok()) {
    ++statistics_.stream_errors;
    if (state_ != LinkState::kConnected) {
      status_message_ = status.message();
    }
  }
}

void OpencrLink::EnterState(LinkState state, std::string message) {
  state_ = state;
  status_message_ = std::move(message);
  if (state != LinkState::kConnected) {
    arm_pending_ = false;
  }
}

void OpencrLink::SetDriveSetpoint(float speed_mps, float steering_rad) {
  setpoint_speed_mps_ = speed_mps;
  setpoint_steering_rad_ = steering_rad;
  setpoint_time_ = clock_.Now();
}

void OpencrLink::ReleaseDrive() {
  setpoint_time_.reset();
}

bool OpencrLink::setpoint_stale() const {
  return !setpoint_time_ || clock_.Now() - *setpoint_time_ > config_.setpoint_timeout;
}

bool OpencrLink::Arm() {
  if (state_ != LinkState::kConnected) {
    return false;
  }
  arm_pending_ = true;
  return true;
}

void OpencrLink::SetStopPath(std::span<const double> steering_rad, double step_m) {
  stop_path_count_ = std::min(steering_rad.size(), kMaxStopPath);
  for (std::size_t k = 0; k < stop_path_count_; ++k) {
    stop_path_rad_[k] = static_cast<float>(steering_rad[k]);
  }
  stop_path_step_m_ = static_cast<float>(step_m);
}

void OpencrLink::EmergencyStop() {
  estop_latched_ = true;
  clear_estop_pending_ = false;
  if (state_ == LinkState::kConnected) {
    SendDriveCommand(clock_.Now());
  }
}

void OpencrLink::ClearEmergencyStop() {
  estop_latched_ = false;
  clear_estop_pending_ = true;
}

std::uint32_t OpencrLink::RequestParam(cyclops_link_ParamId id) {
  cyclops_link_ParamGet get = cyclops_link_ParamGet_init_zero;
  get.request_id = next_request_id_++;
  get.id = id;
  get.all = id == cyclops_link_ParamId_PARAM_UNSPECIFIED;
  Transmit(endpoint_.Encode(get));
  return get.request_id;
}

std::uint32_t OpencrLink::RequestAllParams() {
  return RequestParam(cyclops_link_ParamId_PARAM_UNSPECIFIED);
}

std::uint32_t OpencrLink::SetParam(cyclops_link_ParamId id, float value) {
  cyclops_link_ParamSet set = cyclops_link_ParamSet_init_zero;
  set.request_id = next_request_id_++;
  set.id = id;
  set.value = value;
  Transmit(endpoint_.Encode(set));
  return set.request_id;
}

std::uint32_t OpencrLink::SaveParams(bool restore_defaults) {
  cyclops_link_ParamSave save = cyclops_link_ParamSave_init_zero;
  save.request_id = next_request_id_++;
  save.restore_defaults = restore_defaults;
  Transmit(endpoint_.Encode(save));
  return save.request_id;
}

std::vector<cyclops_link_ParamValue> OpencrLink::TakeParamValues(std::uint32_t request_id) {
  std::vector<cyclops_link_ParamValue> out;
  const auto theirs = std::stable_partition(
      param_values_.begin(), param_values_.end(),
      [&](const cyclops_link_ParamValue& v) { return v.request_id != request_id; });
  out.assign(theirs, param_values_.end());
  param_values_.erase(theirs, param_values_.end());
  return out;
}

std::vector<cyclops_link_Log> OpencrLink::TakeLogs() {
  std::vector<cyclops_link_Log> out(logs_.begin(), logs_.end());
  logs_.clear();
  return out;
}

}  // namespace cyclops::comms

namespace cyclops::comms {
namespace {

using P = OpencrLinkConfig;
using Ms = std::chrono::milliseconds;

// The truck id the firmware must report is the truck's identity, not a tunable.
const ParamSpec<P> kRows[] = {
    {"command_period_ms", [](P& p) -> Ms& { return p.command_period; }, "ms", 1.0, 1000.0,
     "DriveCommand period while a fresh setpoint is set", 1e-3},
    {"heartbeat_period_ms", [](P& p) -> Ms& { return p.heartbeat_period; }, "ms", 1.0, 10000.0,
     "Heartbeat period", 1e-3},
    {"telemetry_timeout_ms", [](P& p) -> Ms& { return p.telemetry_timeout; }, "ms", 1.0, 10000.0,
     "no Telemetry for this long: the firmware is gone", 1e-3},
    {"hello_retry_ms", [](P& p) -> Ms& { return p.hello_retry; }, "ms", 1.0, 10000.0,
     "a Hello is repeated this often until the firmware answers", 1e-3},
    {"setpoint_timeout_ms", [](P& p) -> Ms& { return p.setpoint_timeout; }, "ms", 1.0, 10000.0,
     "an older setpoint is not sent", 1e-3},
};

const ParamTable<P> kTable{"opencr_link", kRows};

}  // namespace

const ParamTable<OpencrLinkConfig>& OpencrLinkParamTable() {
  return kTable;
}

}  // namespace cyclops::comms
