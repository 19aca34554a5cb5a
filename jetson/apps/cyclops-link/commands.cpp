#include "commands.hpp"

#include <csignal>
#include <cstdio>
#include <optional>

#include "cyclops/common/clock.hpp"
#include "cyclops/comms/param_names.hpp"
#include "cyclops/comms/param_replies.hpp"

namespace cyclops::tools {
namespace {

using std::chrono::milliseconds;

volatile std::sig_atomic_t g_stop = 0;

void OnSigint(int) {
  g_stop = 1;
}

double Millis(Duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

std::string FaultText(std::uint32_t faults) {
  if (faults == 0) {
    return "-";
  }
  std::string text;
  for (std::uint32_t bit = 1; bit != 0 && bit <= faults; bit <<= 1) {
    if ((faults & bit) != 0) {
      const char* name = cyclops_link_Fault_name(static_cast<cyclops_link_Fault>(bit));
      text += text.empty() ? "" : ",";
      text += name != nullptr ? name + 6 : "?";  // drop "FAULT_"
    }
  }
  return text;
}

const char* ModeText(cyclops_link_Mode mode) {
  const char* name = cyclops_link_Mode_name(mode);
  return name != nullptr ? name + 5 : "?";  // drop "MODE_"
}

void PrintTelemetry(const comms::TelemetrySample& sample, TimePoint start) {
  const cyclops_link_Telemetry& t = sample.message;
  std::printf(
      "t=%6.2fs %-8s v=%6.3f m/s ref=%5.3f cmd=%5.3f esc=%4uus servo=%4uus steer=%+6.3frad "
      "ack=%u faults=%s\n",
      ToSeconds(sample.received - start), ModeText(t.mode), static_cast<double>(t.speed_mps),
      static_cast<double>(t.speed_ref_mps), static_cast<double>(t.command_mps), t.esc_pulse_us,
      t.servo_pulse_us, static_cast<double>(t.steering_rad), t.last_command_sequence,
      FaultText(t.faults).c_str());
}

void PrintParam(const cyclops_link_ParamValue& v) {
  std::printf("%-26s %12.6g   [%g .. %g]%s%s\n", comms::ParamName(v.id).c_str(),
              static_cast<double>(v.value), static_cast<double>(v.min), static_cast<double>(v.max),
              v.status == cyclops_link_ParamStatus_PARAM_STATUS_OK ? "" : "   ",
              v.status == cyclops_link_ParamStatus_PARAM_STATUS_OK
                  ? ""
                  : cyclops_link_ParamStatus_name(v.status));
}

void PrintStatistics(const comms::LinkStatistics& s,
                     const std::optional<cyclops_link_LinkCounters>& remote) {
  std::printf("link: %llu commands sent, %llu acknowledged",
              static_cast<unsigned long long>(s.commands_sent),
              static_cast<unsigned long long>(s.commands_acknowledged));
  if (s.round_trip.samples > 0) {
    std::printf("; round trip min %.2f / mean %.2f / max %.2f ms", Millis(s.round_trip.min),
                Millis(s.round_trip.mean()), Millis(s.round_trip.max));
  }
  std::printf("\n");
  auto counters = [](const char* who, const cyclops_link_LinkCounters& c) {
    std::printf(
        "%s received %u frames: %u CRC, %u COBS, %u oversize, %u runt, %u version, %u flags, "
        "%u type, %u decode errors; %u lost, %u duplicate, %u stale; %u commands rejected; %u "
        "tx overflows\n",
        who, c.frames_ok, c.crc_errors, c.cobs_errors, c.oversize_frames, c.runt_frames,
        c.unknown_versions, c.reserved_flags, c.unknown_types, c.decode_errors, c.sequence_lost,
        c.sequence_duplicates, c.sequence_stale, c.commands_rejected, c.tx_overflows);
  };
  counters("jetson  ", s.local);
  if (remote) {
    counters("firmware", *remote);
  }
}

}  // namespace

namespace {
const char* g_program_name = "cyclops-link";
}  // namespace

void SetProgramName(const char* name) {
  g_program_name = name;
}

const char* ProgramName() {
  return g_program_name;
}

bool StopRequested() {
  return g_stop != 0;
}
void InstallStopHandler() {
  std::signal(SIGINT, OnSigint);
}

Session::Session(std::unique_ptr<drivers::SerialPort> port, const ConnectOptions& options)
    : port_(std::move(port)),
      link_(*port_, clock_, comms::OpencrLinkConfig{.expected_truck_id = options.truck_id}) {}

std::unique_ptr<Session> Session::Connect(const ConnectOptions& options, int& exit_code) {
  drivers::SerialOptions serial;
  serial.baud_rate = options.baud_rate;
  auto port = drivers::SerialPort::Open(options.port, serial);
  if (!port.ok()) {
    std::fprintf(stderr, "%s: %s\n", ProgramName(), port.status().message().c_str());
    exit_code = kExitPort;
    return nullptr;
  }
  std::unique_ptr<Session> session(new Session(std::move(port).value(), options));
  comms::OpencrLink& link = session->link_;
  session->PollUntil(options.connect_timeout, [&] {
    return link.state() == comms::LinkState::kConnected ||
           link.state() == comms::LinkState::kRejected;
  });
  if (link.state() == comms::LinkState::kRejected) {
    std::fprintf(stderr, "%s: %s: %s\n", ProgramName(), options.port.c_str(),
                 link.status_message().c_str());
    exit_code = kExitFirmware;
    return nullptr;
  }
  if (link.state() != comms::LinkState::kConnected) {
    const std::string why =
        link.status_message().empty() ? "no answer to Hello" : link.status_message();
    std::fprintf(stderr, "%s: %s: no firmware within %lld ms (%s)\n", ProgramName(),
                 options.port.c_str(), static_cast<long long>(options.connect_timeout.count()),
                 why.c_str());
    exit_code = kExitFirmware;
    return nullptr;
  }
  exit_code = 0;
  return session;
}

std::vector<cyclops_link_ParamValue> Session::AwaitReplies(std::uint32_t request,
                                                           std::size_t expected, double timeout_s) {
  comms::ParamReplies replies(request, clock_.Now(), timeout_s, expected);
  comms::AwaitParamReplies(link_, clock_, replies, [this] {
    PrintLogs();
    return !StopRequested();
  });
  return replies.values();
}

void Session::PrintLogs() {
  for (const cyclops_link_Log& log : link_.TakeLogs()) {
    const char* level = cyclops_link_LogLevel_name(log.level);
    std::printf("firmware [%s] %s\n", level != nullptr ? level + 10 : "?",  // "LOG_LEVEL_"
                log.text);
  }
}

void Session::PrintTelemetryAt(double rate_hz) {
  const TimePoint start = clock_.Now();
  const auto period =
      std::chrono::duration_cast<Duration>(std::chrono::duration<double>(1.0 / rate_hz));
  link_.set_telemetry_handler(
      [start, period, next = start](const comms::TelemetrySample& sample) mutable {
        if (sample.received >= next) {
          next += period;
          PrintTelemetry(sample, start);
        }
      });
}

int ShowInfo(Session& session) {
  session.Run(milliseconds(100));  // a few telemetry frames for the counters
  const comms::FirmwareInfo& fw = *session.link().firmware();
  std::printf("firmware %s, truck %u, protocol %u, schema 0x%08x, up %.1f s, reset cause %s\n",
              fw.build_id.c_str(), fw.truck_id, fw.protocol_version, fw.schema_hash,
              fw.uptime_ms / 1000.0, cyclops_link_ResetCause_name(fw.reset_cause));
  if (const auto& t = session.link().telemetry()) {
    std::printf("mode %s, speed %.3f m/s, esc %u us, servo %u us, faults %s, loop overruns %u\n",
                ModeText(t->message.mode), static_cast<double>(t->message.speed_mps),
                t->message.esc_pulse_us, t->message.servo_pulse_us,
                FaultText(t->message.faults).c_str(), t->message.loop_overruns);
  }
  PrintStatistics(session.link().statistics(), session.link().remote_counters());
  return 0;
}

namespace {

int LinkDown(const comms::OpencrLink& link) {
  std::fprintf(stderr, "%s: link %s: %s\n", ProgramName(), comms::ToString(link.state()),
               link.status_message().c_str());
  return kExitFirmware;
}

}  // namespace

int Monitor(Session& session, double duration_s, double rate_hz) {
  comms::OpencrLink& link = session.link();
  session.PrintTelemetryAt(rate_hz);
  const auto duration = duration_s > 0.0 ? milliseconds(static_cast<long long>(duration_s * 1e3))
                                         : milliseconds::max() / 2;
  session.PollUntil(duration, [&] { return link.state() != comms::LinkState::kConnected; });
  session.StopPrintingTelemetry();
  return link.state() == comms::LinkState::kConnected ? 0 : LinkDown(link);
}

int Drive(Session& session, float speed_mps, float steering_rad, double duration_s, double rate_hz,
          double silent_after_s) {
  comms::OpencrLink& link = session.link();
  const Clock& clock = session.clock();
  const TimePoint start = clock.Now();
  auto elapsed_s = [&] { return ToSeconds(clock.Now() - start); };
  session.PrintTelemetryAt(rate_hz);
  link.Arm();
  std::printf("driving at %.2f m/s, steering %+.3f rad for %.1f s\n",
              static_cast<double>(speed_mps), static_cast<double>(steering_rad), duration_s);
  bool silent = false;
  session.PollUntil(milliseconds(static_cast<long long>(duration_s * 1e3)), [&] {
    if (!silent && silent_after_s > 0.0 && elapsed_s() >= silent_after_s) {
      silent = true;
      link.ReleaseDrive();
      std::printf("the Jetson stops sending commands (the firmware is on its own)\n");
    }
    if (!silent) {
      link.SetDriveSetpoint(speed_mps, steering_rad);
    }
    return link.state() != comms::LinkState::kConnected;
  });
  if (!silent) {
    // A controlled stop: command zero until the wheel stops (at most 3 s), then let go.
    std::printf("stopping\n");
    const TimePoint stop_start = clock.Now();
    session.PollUntil(milliseconds(3000), [&] {
      link.SetDriveSetpoint(0.0f, 0.0f);
      const auto& t = link.telemetry();
      return link.state() != comms::LinkState::kConnected ||
             (t && t->message.speed_mps < 0.02f && t->message.esc_pulse_us <= 1500 &&
              clock.Now() - stop_start > milliseconds(100));
    });
  }
  link.ReleaseDrive();
  session.StopPrintingTelemetry();
  session.Run(milliseconds(50));
  PrintStatistics(link.statistics(), link.remote_counters());
  return link.state() == comms::LinkState::kConnected ? 0 : LinkDown(link);
}

int EmergencyStop(Session& session, bool clear) {
  comms::OpencrLink& link = session.link();
  if (clear) {
    link.ClearEmergencyStop();
  } else {
    link.EmergencyStop();
  }
  // Until the firmware's telemetry confirms, for at most a second.
  auto confirmed = [&] {
    const auto& t = link.telemetry();
    return t && (t->message.mode == cyclops_link_Mode_MODE_ESTOP) != clear;
  };
  if (!session.PollUntil(milliseconds(1000), confirmed)) {
    std::fprintf(stderr, "%s: the firmware did not confirm the %s\n", ProgramName(),
                 clear ? "e-stop clear" : "e-stop");
    return kExitRequest;
  }
  std::printf("firmware mode %s\n", ModeText(link.telemetry()->message.mode));
  return 0;
}

int ListParams(Session& session) {
  comms::OpencrLink& link = session.link();
  const std::size_t expected = comms::AllParamIds().size();
  const std::vector<cyclops_link_ParamValue> values =
      session.AwaitReplies(link.RequestAllParams(), expected, 2.0);
  for (const cyclops_link_ParamValue& v : values) {
    PrintParam(v);
  }
  const std::size_t got = values.size();
  if (got < expected) {
    std::fprintf(stderr, "%s: %zu of %zu parameters arrived\n", ProgramName(), got, expected);
    return kExitRequest;
  }
  return 0;
}

namespace {

int AwaitParam(Session& session, std::uint32_t request) {
  const std::vector<cyclops_link_ParamValue> replies = session.AwaitReplies(request, 1, 1.0);
  if (replies.empty()) {
    std::fprintf(stderr, "%s: no answer from the firmware\n", ProgramName());
    return kExitRequest;
  }
  const cyclops_link_ParamValue& reply = replies.front();
  if (reply.id == cyclops_link_ParamId_PARAM_UNSPECIFIED) {
    std::printf("parameter store: %s\n", cyclops_link_ParamStatus_name(reply.status));
  } else {
    PrintParam(reply);
  }
  return reply.status == cyclops_link_ParamStatus_PARAM_STATUS_OK ? 0 : kExitRequest;
}

std::optional<cyclops_link_ParamId> ParseName(const std::string& name) {
  const auto id = comms::ParamIdFromName(name);
  if (!id) {
    std::fprintf(stderr, "%s: unknown parameter '%s' (see 'param list')\n", ProgramName(),
                 name.c_str());
  }
  return id;
}

}  // namespace

int GetParam(Session& session, const std::string& name) {
  const auto id = ParseName(name);
  return id ? AwaitParam(session, session.link().RequestParam(*id)) : kExitRequest;
}

int SetParam(Session& session, const std::string& name, float value) {
  const auto id = ParseName(name);
  return id ? AwaitParam(session, session.link().SetParam(*id, value)) : kExitRequest;
}

int SaveParams(Session& session, bool restore_defaults) {
  return AwaitParam(session, session.link().SaveParams(restore_defaults));
}

}  // namespace cyclops::tools
