#include "cyclops/fw/firmware.hpp"

#include <array>
#include <cstring>

#include "cyclops/link/protocol.hpp"

namespace cyclops::fw {
namespace {

constexpr std::uint64_t MsToUs(float ms) {
  return static_cast<std::uint64_t>(ms) * 1000u;
}

CommandGate::Config GateConfig(const Params& p) {
  return {MsToUs(p.command_timeout_ms), MsToUs(p.disarm_timeout_ms), p.failsafe_decel_mps2,
          p.speed_max_mps};
}

SpeedController::Gains Gains(const Params& p) {
  return {p.speed_kf, p.speed_kp, p.speed_ki_per_s, p.speed_ka, p.speed_max_mps};
}

MotorMap MakeMotorMap(const Params& p) {
  return MotorMap(p.motor_a_mps_per_us2, p.motor_b_mps_per_us, p.motor_c_mps, p.esc_neutral_us,
                  p.esc_max_us);
}

std::uint32_t UptimeMs(std::uint64_t now_us) {
  return static_cast<std::uint32_t>(now_us / 1000u);
}

// Appends `text` to the bounded string `out` (of capacity `size`, always terminated).
void Append(char* out, std::size_t size, const char* text) {
  std::size_t used = std::strlen(out);
  while (*text != '\0' && used + 1 < size) {
    out[used++] = *text++;
  }
  out[used] = '\0';
}

Params LoadStored(hal::ParamStore& store, const Params& defaults, ParamLoad& load) {
  std::array<std::uint8_t, kParamImageMaxSize> image{};
  Params params = defaults;
  load = store.Read(image) ? LoadParams(image, params) : ParamLoad::kCorrupt;
  return params;
}

}  // namespace

Firmware::Firmware(const hal::Board& board, const Params& defaults, const char* build_id)
    : board_(board),
      defaults_(defaults),
      params_(LoadStored(board.param_store, defaults, param_load_)),
      build_id_(build_id),
      gate_(GateConfig(params_)),
      speed_loop_(Gains(params_)),
      motor_map_(MakeMotorMap(params_)),
      steering_(params_.servo_center_us, params_.servo_scale_us_per_rad, params_.servo_min_us,
                params_.servo_max_us, params_.servo_slew_rad_per_s),
      encoder_speed_(params_.encoder_counts_per_rev, params_.wheel_diameter_m,
                     params_.speed_filter_hz, params_.zero_speed_timeout_ms * 1e-3f),
      esc_pulse_us_(static_cast<std::uint16_t>(params_.esc_neutral_us)) {
  ApplyParams();
  board_.esc.SetPulseUs(esc_pulse_us_);
  board_.servo.SetPulseUs(steering_.pulse_us());
  const std::uint64_t now = board_.clock.NowUs();
  next_tick_us_ = now + period_us_;
  next_telemetry_us_ = now + telemetry_period_us_;
  next_heartbeat_us_ = now + kHeartbeatPeriodUs;
  last_telemetry_us_ = now;
  mode_since_us_ = now;
}

void Firmware::ApplyParams() {
  period_us_ = MsToUs(params_.loop_period_ms);
  telemetry_period_us_ = MsToUs(params_.telemetry_period_ms);
  gate_.set_config(GateConfig(params_));
  speed_loop_.set_gains(Gains(params_));
  motor_map_ = MakeMotorMap(params_);
  steering_.Configure(params_.servo_center_us, params_.servo_scale_us_per_rad, params_.servo_min_us,
                      params_.servo_max_us, params_.servo_slew_rad_per_s);
  encoder_speed_.Configure(params_.encoder_counts_per_rev, params_.wheel_diameter_m,
                           params_.speed_filter_hz, params_.zero_speed_timeout_ms * 1e-3f);
}

void Firmware::Poll() {
  // Not zero-initialised: Read fills what it reports, and this runs on every wake-up.
  std::array<std::uint8_t, 64> rx;  // NOLINT(cppcoreguidelines-pro-type-member-init)
  bool received = false;
  for (;;) {
    const std::size_t n = board_.link.Read(rx);
    if (n == 0) {
      break;
    }
    received = true;
    const std::uint64_t now = board_.clock.NowUs();
    last_host_frame_us_ = now;
    endpoint_.Receive(std::span(rx.data(), n),
                      [&](const link::AnyMessage& message) { OnMessage(message, now); });
  }
  // Nothing arrived and nothing is due: the common case of a main loop that wakes often.
  const std::uint64_t now = board_.clock.NowUs();
  if (!received && now < next_deadline_us() && !hello_pending_ && param_dump_next_ == 0) {
    return;
  }
  if (hello_pending_) {
    SendHello(now, 0);
  }
  bool ticked = false;
  bool tick_on_time = false;
  if (now >= next_tick_us_) {
    // A whole period late means a tick was missed: count it and re-phase rather than burst.
    tick_on_time = now < next_tick_us_ + period_us_;
    if (tick_on_time) {
      next_tick_us_ += period_us_;
    } else {
      ++loop_overruns_;
      next_tick_us_ = now + period_us_;
    }
    ControlTick(now);
    ticked = true;
  }
  const bool telemetry_on_time = now - last_telemetry_us_ <= 2 * telemetry_period_us_;
  if (now >= next_telemetry_us_) {
    next_telemetry_us_ = now + telemetry_period_us_;
    SendTelemetry(now);
    last_telemetry_us_ = now;
  }
  if (now >= next_heartbeat_us_) {
    next_heartbeat_us_ = now + kHeartbeatPeriodUs;
    cyclops_link_Heartbeat beat = cyclops_link_Heartbeat_init_zero;
    beat.uptime_ms = UptimeMs(now);
    beat.mode = gate_.mode();
    // The counters ride on every fifth heartbeat (1 Hz): encoding them costs more than the
    // rest of a control tick.
    beat.has_link = heartbeats_sent_++ % 5 == 0;
    if (beat.has_link) {
      beat.link = endpoint_.counters();
    }
    Send(beat);
  }
  ContinueParamDump();
  // The hardware watchdog is fed once per control tick, and only when every periodic task ran
  // on schedule: a loop that keeps overrunning ends in a reset even though it still runs.
  if (ticked) {
    if (tick_on_time && telemetry_on_time) {
      board_.watchdog.Kick();
    } else {
      ++kicks_withheld_;
    }
  }
}

std::uint64_t Firmware::next_deadline_us() const {
  std::uint64_t next = next_tick_us_;
  next = next_telemetry_us_ < next ? next_telemetry_us_ : next;
  return next_heartbeat_us_ < next ? next_heartbeat_us_ : next;
}

void Firmware::OnMessage(const link::AnyMessage& message, std::uint64_t now_us) {
  switch (message.type) {
    case link::MessageType::kHello:
      OnHostHello(message.hello, now_us);
      return;
    case link::MessageType::kDriveCommand:
      OnDriveCommand(message.drive_command, now_us);
      return;
    case link::MessageType::kParamSet:
      OnParamSet(message.param_set);
      return;
    case link::MessageType::kParamGet:
      OnParamGet(message.param_get);
      return;
    case link::MessageType::kParamSave:
      OnParamSave(message.param_save);
      return;
    case link::MessageType::kHeartbeat:
      return;  // the host is alive; only DriveCommands feed the command watchdog
    case link::MessageType::kTelemetry:
    case link::MessageType::kParamValue:
    case link::MessageType::kLog:
      break;
  }
  endpoint_.CountUnexpectedType();
}

void Firmware::OnHostHello(const cyclops_link_Hello& hello, std::uint64_t now_us) {
  // Whatever the host, its Hello ends the previous session: stop driving on its commands.
  endpoint_.RestartSession();
  gate_.StartSession();
  session_open_ = hello.role == cyclops_link_Role_ROLE_HOST &&
                  hello.protocol_version == link::kProtocolVersion &&
                  hello.schema_hash == link::kSchemaHash;
  SendHello(now_us, session_open_ ? hello.session_id : 0);
  if (!session_open_) {
    static constexpr const char* kParts[] = {"host Hello refused: protocol or schema mismatch"};
    SendLog(cyclops_link_LogLevel_LOG_LEVEL_ERROR, now_us, kParts, 1);
  } else if (param_load_ != ParamLoad::kLoaded && !param_load_reported_) {
    // Tell the first host where the parameters came from: a log at boot would be lost.
    param_load_reported_ = true;
    const char* parts[] = {"parameter store ", ToString(param_load_), ": build defaults in use"};
    SendLog(param_load_ == ParamLoad::kEmpty ? cyclops_link_LogLevel_LOG_LEVEL_INFO
                                             : cyclops_link_LogLevel_LOG_LEVEL_WARNING,
            now_us, parts, 3);
  }
  OnModeChange(now_us);
}

void Firmware::OnDriveCommand(const cyclops_link_DriveCommand& command, std::uint64_t now_us) {
  if (!session_open_ || gate_.OnCommand(command, now_us) != CommandVerdict::kAccepted) {
    endpoint_.CountRejectedCommand();
  }
  OnModeChange(now_us);
}

void Firmware::OnParamSet(const cyclops_link_ParamSet& request) {
  cyclops_link_ParamStatus status = cyclops_link_ParamStatus_PARAM_STATUS_BUSY;
  if (session_open_) {
    status = SetParam(params_, request.id, request.value, gate_.outputs_live());
  }
  if (status == cyclops_link_ParamStatus_PARAM_STATUS_OK) {
    ApplyParams();
  }
  SendParamValue(request.request_id, request.id, status);
}

void Firmware::OnParamGet(const cyclops_link_ParamGet& request) {
  if (request.all) {
    param_dump_request_ = request.request_id;
    param_dump_next_ = 1;
    ContinueParamDump();
    return;
  }
  const cyclops_link_ParamStatus status = FindParamSpec(request.id) != nullptr
                                              ? cyclops_link_ParamStatus_PARAM_STATUS_OK
                                              : cyclops_link_ParamStatus_PARAM_STATUS_UNKNOWN_ID;
  SendParamValue(request.request_id, request.id, status);
}

void Firmware::OnParamSave(const cyclops_link_ParamSave& request) {
  cyclops_link_ParamStatus status = cyclops_link_ParamStatus_PARAM_STATUS_BUSY;
  if (session_open_ && !gate_.outputs_live()) {
    if (request.restore_defaults) {
      params_ = defaults_;
      ApplyParams();
    }
    std::array<std::uint8_t, kParamImageMaxSize> image{};
    const std::size_t size = SerializeParams(params_, image);
    param_store_failed_ = size == 0 || !board_.param_store.Write(std::span(image.data(), size));
    status = param_store_failed_ ? cyclops_link_ParamStatus_PARAM_STATUS_STORE_FAILED
                                 : cyclops_link_ParamStatus_PARAM_STATUS_OK;
    if (!param_store_failed_) {
      param_load_ = ParamLoad::kLoaded;
    }
  }
  SendParamValue(request.request_id, cyclops_link_ParamId_PARAM_UNSPECIFIED, status);
}

void Firmware::ContinueParamDump() {
  while (param_dump_next_ != 0 && param_dump_next_ <= ParamSpecs().size()) {
    if (board_.link.WritableBytes() < framing::kMaxEncodedFrameSize) {
      return;  // resumes on a later Poll, as the ring drains
    }
    SendParamValue(param_dump_request_, static_cast<cyclops_link_ParamId>(param_dump_next_),
                   cyclops_link_ParamStatus_PARAM_STATUS_OK);
    ++param_dump_next_;
  }
  param_dump_next_ = 0;
}

void Firmware::SendParamValue(std::uint32_t request_id, cyclops_link_ParamId id,
                              cyclops_link_ParamStatus status) {
  cyclops_link_ParamValue reply = cyclops_link_ParamValue_init_zero;
  reply.request_id = request_id;
  reply.id = id;
  reply.status = status;
  if (const ParamSpec* spec = FindParamSpec(id)) {
    reply.value = params_.*(spec->field);
    reply.min = spec->min;
    reply.max = spec->max;
  }
  Send(reply);
}

void Firmware::ControlTick(std::uint64_t now_us) {
  const float dt_s = static_cast<float>(period_us_) * 1e-6f;
  const float speed_mps = encoder_speed_.Update(board_.encoder.Read(), now_us, dt_s);
  gate_.Update(now_us, dt_s,
               {speed_mps > params_.standstill_mps, encoder_speed_.count(),
                encoder_speed_.metres_per_count()});
  OnModeChange(now_us);

  const float target_mps = gate_.speed_target_mps();
  if (gate_.mode() == cyclops_link_Mode_MODE_ARMED && target_mps > 0.0f) {
    const SpeedLoopTerms& terms = speed_loop_.Step(target_mps, speed_mps, dt_s);
    esc_pulse_us_ = motor_map_.PulseUs(terms.command_mps);
  } else {
    // Stopped, failing safe, disarmed or e-stopped: no throttle, and no integrator left over.
    speed_loop_.Reset();
    esc_pulse_us_ = EscPulse(now_us, speed_mps);
  }
  board_.esc.SetPulseUs(esc_pulse_us_);
  board_.servo.SetPulseUs(steering_.Step(gate_.steering_target_rad(), dt_s));
}

std::uint16_t Firmware::EscPulse(std::uint64_t now_us, float speed_mps) const {
  if (params_.esc_brake_us <= 0.0f) {
    return motor_map_.PulseUs(0.0f);  // a forward-only ESC: neutral, the truck coasts
  }
  // With a braking ESC: after an e-stop, brake for its set time; when failing safe, brake
  // while the truck is faster than the fail-safe ramp allows.
  const bool braking =
      (gate_.mode() == cyclops_link_Mode_MODE_ESTOP &&
       now_us - mode_since_us_ < MsToUs(params_.estop_brake_ms)) ||
      (gate_.mode() == cyclops_link_Mode_MODE_FAILSAFE && speed_mps > gate_.speed_target_mps());
  return braking ? static_cast<std::uint16_t>(params_.esc_brake_us) : motor_map_.PulseUs(0.0f);
}

std::uint32_t Firmware::Faults() const {
  std::uint32_t faults = 0;
  const cyclops_link_Mode mode = gate_.mode();
  if (mode == cyclops_link_Mode_MODE_FAILSAFE) {
    faults |= cyclops_link_Fault_FAULT_COMMAND_TIMEOUT;
  }
  if (gate_.timed_out_since_arm()) {
    faults |= cyclops_link_Fault_FAULT_WATCHDOG_TRIPPED;
  }
  if (mode == cyclops_link_Mode_MODE_ESTOP) {
    faults |= cyclops_link_Fault_FAULT_ESTOP;
  }
  if (loop_overruns_ != 0) {
    faults |= cyclops_link_Fault_FAULT_LOOP_OVERRUN;
  }
  if (endpoint_.counters().tx_overflows != 0) {
    faults |= cyclops_link_Fault_FAULT_TX_OVERFLOW;
  }
  if (board_.clock.NowUs() - last_host_frame_us_ > kHostSilentUs) {
    faults |= cyclops_link_Fault_FAULT_HOST_SILENT;
  }
  if (param_store_failed_ || param_load_ == ParamLoad::kCorrupt ||
      param_load_ == ParamLoad::kInvalid) {
    faults |= cyclops_link_Fault_FAULT_PARAM_STORE;
  }
  return faults;
}

void Firmware::SendTelemetry(std::uint64_t now_us) {
  cyclops_link_Telemetry t = cyclops_link_Telemetry_init_zero;
  t.sequence = telemetry_sequence_++;
  t.mcu_time_us = now_us;
  t.mode = gate_.mode();
  t.faults = Faults();
  t.speed_mps = encoder_speed_.speed_mps();
  t.encoder_count = encoder_speed_.count();
  t.speed_ref_mps = gate_.speed_target_mps();
  const SpeedLoopTerms& terms = speed_loop_.terms();
  t.ff_term_mps = terms.ff_mps;
  t.p_term_mps = terms.p_mps;
  t.i_term_mps = terms.i_mps;
  t.aw_term_mps = terms.aw_mps;
  t.command_mps = terms.command_mps;
  t.esc_pulse_us = esc_pulse_us_;
  t.servo_pulse_us = steering_.pulse_us();
  t.steering_rad = steering_.angle_rad();
  t.last_command_sequence = gate_.last_sequence();
  const std::uint64_t age = now_us - gate_.last_accepted_us();
  t.last_command_age_us = gate_.last_accepted_us() == 0 || age > 0xFFFFFFFFu
                              ? 0xFFFFFFFFu
                              : static_cast<std::uint32_t>(age);
  t.loop_overruns = loop_overruns_;
  Send(t);
}

void Firmware::SendHello(std::uint64_t now_us, std::uint32_t session_id) {
  cyclops_link_Hello hello = cyclops_link_Hello_init_zero;
  hello.protocol_version = link::kProtocolVersion;
  hello.schema_hash = link::kSchemaHash;
  std::strncpy(hello.build_id, build_id_, sizeof hello.build_id - 1);
  hello.truck_id = static_cast<std::uint32_t>(params_.truck_id);
  hello.role = cyclops_link_Role_ROLE_FIRMWARE;
  hello.reset_cause = board_.reset_cause;
  hello.uptime_ms = UptimeMs(now_us);
  hello.session_id = session_id;
  const bool sent = Transmit(endpoint_.EncodeAfterDelimiter(hello));
  // The boot announcement is retried until the ring takes it; an answer is not: the host
  // repeats its Hello if ours was lost.
  hello_pending_ = session_id == 0 && !sent && hello_pending_;
}

void Firmware::OnModeChange(std::uint64_t now_us) {
  if (gate_.mode_changes() == seen_mode_changes_) {
    return;
  }
  const cyclops_link_Mode from = logged_mode_;
  seen_mode_changes_ = gate_.mode_changes();
  logged_mode_ = gate_.mode();
  mode_since_us_ = now_us;
  const char* parts[] = {"mode ", cyclops_link_Mode_name(from),
                         " -> ",  cyclops_link_Mode_name(gate_.mode()),
                         ": ",    ToString(gate_.mode_cause())};
  const bool bad = gate_.mode_cause() == ModeCause::kCommandTimeout ||
                   gate_.mode_cause() == ModeCause::kDisarmTimeout ||
                   gate_.mode_cause() == ModeCause::kEstopCommand;
  SendLog(bad ? cyclops_link_LogLevel_LOG_LEVEL_WARNING : cyclops_link_LogLevel_LOG_LEVEL_INFO,
          now_us, parts, sizeof parts / sizeof parts[0]);
}

void Firmware::SendLog(cyclops_link_LogLevel level, std::uint64_t now_us, const char* const* parts,
                       std::size_t count) {
  cyclops_link_Log log = cyclops_link_Log_init_zero;
  log.level = level;
  log.uptime_ms = UptimeMs(now_us);
  for (std::size_t i = 0; i < count; ++i) {
    Append(log.text, sizeof log.text, parts[i]);
  }
  Send(log);
}

bool Firmware::Transmit(std::span<const std::uint8_t> frame) {
  if (frame.empty()) {
    return false;
  }
  if (board_.link.WritableBytes() < frame.size()) {
    endpoint_.CountTxOverflow();
    return false;
  }
  board_.link.Write(frame);
  return true;
}

}  // namespace cyclops::fw
