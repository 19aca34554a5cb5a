#pragma once

#include <cstddef>
#include <cstdint>

#include "cyclops/fw/command_gate.hpp"
#include "cyclops/fw/encoder_speed.hpp"
#include "cyclops/fw/hal/board.hpp"
#include "cyclops/fw/motor_map.hpp"
#include "cyclops/fw/param_image.hpp"
#include "cyclops/fw/params.hpp"
#include "cyclops/fw/speed_controller.hpp"
#include "cyclops/fw/steering_map.hpp"
#include "cyclops/link/endpoint.hpp"

namespace cyclops::fw {

// The whole portable firmware: the link session, the command gate, the speed loop and the
// actuator maps, scheduled from one Poll() that the board's main loop calls as often as it can.
// Owns no hardware; everything comes in through hal::Board. No heap; one static instance.
class Firmware {
 public:
  static constexpr std::uint64_t kHeartbeatPeriodUs = 200'000;
  // No byte from the host for this long is reported as FAULT_HOST_SILENT.
  static constexpr std::uint64_t kHostSilentUs = 1'000'000;

  // Starts from `defaults`, replaced by the parameters in the board's store if it holds a valid
  // image (param_load() says which).
  Firmware(const hal::Board& board, const Params& defaults, const char* build_id);
  Firmware(const Firmware&) = delete;
  Firmware& operator=(const Firmware&) = delete;

  // Handles received bytes, then runs the control tick, telemetry and heartbeat when due.
  void Poll();
  // When Poll next has timed work, so that a board may sleep until then (or until a byte).
  std::uint64_t next_deadline_us() const;

  const CommandGate& gate() const { return gate_; }
  const Params& params() const { return params_; }
  bool session_open() const { return session_open_; }
  std::uint16_t esc_pulse_us() const { return esc_pulse_us_; }
  std::uint16_t servo_pulse_us() const { return steering_.pulse_us(); }
  float speed_mps() const { return encoder_speed_.speed_mps(); }
  std::uint32_t loop_overruns() const { return loop_overruns_; }
  ParamLoad param_load() const { return param_load_; }
  std::uint32_t watchdog_kicks_withheld() const { return kicks_withheld_; }
  cyclops_link_LinkCounters link_counters() const { return endpoint_.counters(); }

 private:
  void OnMessage(const link::AnyMessage& message, std::uint64_t now_us);
  void OnHostHello(const cyclops_link_Hello& hello, std::uint64_t now_us);
  void OnDriveCommand(const cyclops_link_DriveCommand& command, std::uint64_t now_us);
  void OnParamSet(const cyclops_link_ParamSet& request);
  void OnParamGet(const cyclops_link_ParamGet& request);
  void OnParamSave(const cyclops_link_ParamSave& request);
  void ControlTick(std::uint64_t now_us);
  void SendTelemetry(std::uint64_t now_us);
  void SendHello(std::uint64_t now_us, std::uint32_t session_id);
  void SendParamValue(std::uint32_t request_id, cyclops_link_ParamId id,
                      cyclops_link_ParamStatus status);
  void ContinueParamDump();
  void OnModeChange(std::uint64_t now_us);
  std::uint16_t EscPulse(std::uint64_t now_us, float speed_mps) const;
  void SendLog(cyclops_link_LogLevel level, std::uint64_t now_us, const char* const* parts,
               std::size_t count);
  void ApplyParams();
  std::uint32_t Faults() const;

  // Writes a whole frame or, if the transmit ring cannot take all of it, nothing.
  bool Transmit(std::span<const std::uint8_t> frame);
  template <class Message>
  bool Send(const Message& message) {
    return Transmit(endpoint_.Encode(message));
  }

  hal::Board board_;
  Params defaults_;
  // Before params_: the constructor sets it while loading params_ from the store.
  ParamLoad param_load_ = ParamLoad::kEmpty;
  Params params_;
  bool param_store_failed_ = false;
  bool param_load_reported_ = false;
  const char* build_id_;
  link::Endpoint endpoint_;
  CommandGate gate_;
  SpeedController speed_loop_;
  MotorMap motor_map_;
  SteeringMap steering_;
  EncoderSpeed encoder_speed_;

  bool session_open_ = false;
  bool hello_pending_ = true;
  std::uint64_t period_us_ = 0;
  std::uint64_t telemetry_period_us_ = 0;
  std::uint64_t next_tick_us_ = 0;
  std::uint64_t next_telemetry_us_ = 0;
  std::uint64_t next_heartbeat_us_ = 0;
  std::uint32_t telemetry_sequence_ = 0;
  std::uint32_t heartbeats_sent_ = 0;
  std::uint32_t loop_overruns_ = 0;
  std::uint32_t seen_mode_changes_ = 0;
  cyclops_link_Mode logged_mode_ = cyclops_link_Mode_MODE_DISARMED;
  std::uint64_t mode_since_us_ = 0;
  std::uint64_t last_telemetry_us_ = 0;
  std::uint64_t last_host_frame_us_ = 0;
  std::uint32_t kicks_withheld_ = 0;
  std::uint16_t esc_pulse_us_ = 0;
  // A ParamGet(all) in progress: the next id to send, 0 when none.
  std::uint32_t param_dump_next_ = 0;
  std::uint32_t param_dump_request_ = 0;
};

}  // namespace cyclops::fw
