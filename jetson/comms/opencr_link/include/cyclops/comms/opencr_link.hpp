#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cyclops/common/byte_stream.hpp"
#include "cyclops/common/clock.hpp"
#include "cyclops/common/param_spec.hpp"
#include "cyclops/link/endpoint.hpp"

namespace cyclops::comms {

struct OpencrLinkConfig {
  // DriveCommand rate while a fresh setpoint is set (50 Hz).
  std::chrono::milliseconds command_period{20};
  std::chrono::milliseconds heartbeat_period{200};
  // No Telemetry for this long: the firmware is gone; stop driving.
  std::chrono::milliseconds telemetry_timeout{200};
  // How often a Hello is repeated until the firmware answers (a QEMU pty drops output for ~1 s
  // after the host opens it, so the first ones may go unanswered).
  std::chrono::milliseconds hello_retry{250};
  // A setpoint older than this is not sent: the caller stopped updating it.
  std::chrono::milliseconds setpoint_timeout{100};
  // The truck this Jetson belongs to; a firmware reporting another is refused.
  std::optional<std::uint32_t> expected_truck_id;
};

// Every key of the section `opencr_link`, its unit and range (docs/params.md lists them).
const ParamTable<OpencrLinkConfig>& OpencrLinkParamTable();

enum class LinkState {
  kConnecting,  // sending Hello, waiting for the firmware's
  kConnected,   // compatible firmware, telemetry flowing
  kRejected,    // the firmware's protocol, schema or truck differs; never drives it
  kLost,        // telemetry stopped; re-handshaking
};

const char* ToString(LinkState state);

struct FirmwareInfo {
  std::uint32_t protocol_version = 0;
  std::uint32_t schema_hash = 0;
  std::string build_id;
  std::uint32_t truck_id = 0;
  cyclops_link_ResetCause reset_cause = cyclops_link_ResetCause_RESET_CAUSE_UNKNOWN;
  std::uint32_t uptime_ms = 0;
};

struct TelemetrySample {
  cyclops_link_Telemetry message;
  TimePoint received;
};

struct RoundTrip {
  std::uint64_t samples = 0;
  Duration last{};
  Duration min = Duration::max();
  Duration max{};
  Duration total{};

  void Add(Duration d);
  Duration mean() const {
    return samples == 0 ? Duration{} : total / static_cast<Duration::rep>(samples);
  }
};

struct LinkStatistics {
  // What this end received (framing, decoding, sequence).
  cyclops_link_LinkCounters local = cyclops_link_LinkCounters_init_zero;
  std::uint64_t commands_sent = 0;
  std::uint64_t commands_acknowledged = 0;
  // Command sent -> acknowledged in Telemetry, less the time it waited in the firmware for the
  // next Telemetry: the link's own round trip.
  RoundTrip round_trip;
  std::uint32_t link_losses = 0;
  std::uint32_t stream_errors = 0;
  std::uint32_t firmware_restarts = 0;
  std::uint32_t logs_dropped = 0;
};

// The Jetson's end of the firmware link, over any ByteStream. Not thread-safe: one thread calls
// Poll and the setters (the truck program's I/O loop).
//
// Safety contract: DriveCommands go out only while the link is connected to a compatible
// firmware and the caller keeps its setpoint fresh; arming is explicit (Arm) and never
// repeated by the link after the firmware disarms; an e-stop is sent on every command until
// cleared, carrying the setpoint's steering while it is fresh (a stop cuts propulsion, never
// steering). Everything else falls to the firmware's own watchdog.
class OpencrLink {
 public:
  using TelemetryHandler = std::function<void(const TelemetrySample&)>;

  OpencrLink(ByteStream& stream, const Clock& clock, OpencrLinkConfig config = {});

  // Reads what has arrived (waiting up to `wait` for it), handles it, and sends whatever is due.
  void Poll(std::chrono::milliseconds wait = std::chrono::milliseconds{0});

  LinkState state() const { return state_; }
  // Why the link is not connected (rejection reason, loss cause), or empty.
  const std::string& status_message() const { return status_message_; }
  const std::optional<FirmwareInfo>& firmware() const { return firmware_; }
  const std::optional<TelemetrySample>& telemetry() const { return telemetry_; }
  LinkStatistics statistics() const;
  // The firmware's receive counters, from its latest heartbeat (5 Hz).
  const std::optional<cyclops_link_LinkCounters>& remote_counters() const {
    return remote_counters_;
  }
  void set_telemetry_handler(TelemetryHandler handler) { on_telemetry_ = std::move(handler); }

  // The speed and steering to command, stamped now; resent each command period while fresh.
  void SetDriveSetpoint(float speed_mps, float steering_rad);
  // Where the truck would steer as it rolls on, should this end fall silent (DriveCommand
  // stop_path_rad: at each `step_m` of wheel distance, at most kMaxStopPath angles); sent with
  // the setpoint while it is fresh. Empty: the firmware holds the last angle.
  void SetStopPath(std::span<const double> steering_rad, double step_m);
  static constexpr std::size_t kMaxStopPath =
      sizeof(cyclops_link_DriveCommand::stop_path_rad) / sizeof(float);
  // Stops sending DriveCommands at once; the firmware ramps down and disarms on its own.
  void ReleaseDrive();
  // Asks the firmware to arm with the next commands; cleared once it reports ARMED. False
  // (and nothing sent) unless connected.
  bool Arm();
  bool arm_pending() const { return arm_pending_; }
  // Latches an e-stop: sent at once and on every command period until ClearEmergencyStop; the
  // setpoint's steering still steers the rolling truck.
  void EmergencyStop();
  void ClearEmergencyStop();
  bool setpoint_stale() const;

  // Parameter requests; each returns the request id its ParamValue will carry (param_replies.hpp
  // waits for them).
  std::uint32_t RequestParam(cyclops_link_ParamId id);
  std::uint32_t RequestAllParams();
  std::uint32_t SetParam(cyclops_link_ParamId id, float value);
  // Writes the parameters in force to the firmware's flash (optionally defaults first); the
  // reply is a ParamValue with id PARAM_UNSPECIFIED.
  std::uint32_t SaveParams(bool restore_defaults);
  // The replies to request `request_id` received since the last call, in order; the others
  // stay for their own requesters (the oldest are dropped past kMaxQueued).
  std::vector<cyclops_link_ParamValue> TakeParamValues(std::uint32_t request_id);
  // Firmware Log lines received since the last call.
  std::vector<cyclops_link_Log> TakeLogs();

 private:
  static constexpr std::size_t kSentRing = 64;
  static constexpr std::size_t kMaxQueued = 256;

  void Receive(std::chrono::milliseconds wait, TimePoint now);
  void OnMessage(const link::AnyMessage& message, TimePoint now);
  void OnFirmwareHello(const cyclops_link_Hello& hello, TimePoint now);
  void OnTelemetry(const cyclops_link_Telemetry& telemetry, TimePoint now);
  void SendDue(TimePoint now);
  void MaybeSendHello(TimePoint now);
  void SendHello(TimePoint now);
  void SendDriveCommand(TimePoint now);
  void EnterState(LinkState state, std::string message);
  void Transmit(std::span<const std::uint8_t> frame);

  ByteStream& stream_;
  const Clock& clock_;
  OpencrLinkConfig config_;
  link::Endpoint endpoint_;

  LinkState state_ = LinkState::kConnecting;
  std::string status_message_;
  std::optional<FirmwareInfo> firmware_;
  std::optional<TelemetrySample> telemetry_;
  std::optional<cyclops_link_LinkCounters> remote_counters_;
  TelemetryHandler on_telemetry_;
  LinkStatistics statistics_;

  // The session our latest Hello opens; replies carrying another id are stale.
  std::uint32_t session_id_ = 0;
  std::uint32_t sessions_opened_ = 0;
  std::optional<TimePoint> last_hello_sent_;
  TimePoint connected_at_{};
  TimePoint last_heartbeat_sent_{};
  TimePoint last_command_sent_{};

  std::optional<TimePoint> setpoint_time_;
  float setpoint_speed_mps_ = 0.0f;
  float setpoint_steering_rad_ = 0.0f;
  std::array<float, kMaxStopPath> stop_path_rad_{};
  std::size_t stop_path_count_ = 0;
  float stop_path_step_m_ = 0.0f;
  bool arm_pending_ = false;
  bool estop_latched_ = false;
  bool clear_estop_pending_ = false;

  std::uint32_t command_sequence_ = 0;
  std::uint32_t last_acknowledged_ = 0;
  struct Sent {
    std::uint32_t sequence = 0;
    TimePoint at{};
  };
  std::array<Sent, kSentRing> sent_{};

  std::uint32_t next_request_id_ = 1;
  std::deque<cyclops_link_ParamValue> param_values_;
  std::deque<cyclops_link_Log> logs_;
};

}  // namespace cyclops::comms
