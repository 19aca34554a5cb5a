#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "cyclops/comms/opencr_link.hpp"
#include "cyclops/drivers/serial_port.hpp"

namespace cyclops::tools {

// Exit codes: 0 done, 1 the port cannot be opened, 2 no compatible firmware, 3 a request failed.
inline constexpr int kExitPort = 1;
inline constexpr int kExitFirmware = 2;
inline constexpr int kExitRequest = 3;

struct ConnectOptions {
  std::string port;
  int baud_rate = 921600;
  std::chrono::milliseconds connect_timeout{3000};
  std::optional<std::uint32_t> truck_id;
};

// The name error messages begin with: the tool that runs these commands (cyclops-link, or
// cyclops-calibrate for its motor sweep).
void SetProgramName(const char* name);
const char* ProgramName();

// Set by SIGINT; long-running commands end gracefully when it is.
bool StopRequested();
void InstallStopHandler();

// An open port with a handshaken link, for one command of the tool.
class Session {
 public:
  // Opens the port and waits for a compatible firmware. On failure prints one line naming the
  // port (or the firmware) and the cause, and returns the exit code in `exit_code`.
  static std::unique_ptr<Session> Connect(const ConnectOptions& options, int& exit_code);

  comms::OpencrLink& link() { return link_; }
  const Clock& clock() const { return clock_; }

  // Polls the link, printing firmware log lines as they arrive, until `done()` holds (true),
  // `timeout` passes or Ctrl-C (false).
  template <class Done>
  bool PollUntil(std::chrono::milliseconds timeout, Done&& done) {
    const TimePoint end = clock_.Now() + timeout;
    while (clock_.Now() < end && !StopRequested()) {
      link_.Poll(std::chrono::milliseconds(2));
      PrintLogs();
      if (done()) {
        return true;
      }
    }
    return false;
  }
  // The replies to parameter request `request` (`expected` of them) as they come within
  // `timeout_s`, printing firmware log lines meanwhile: fewer on a timeout or Ctrl-C.
  std::vector<cyclops_link_ParamValue> AwaitReplies(std::uint32_t request, std::size_t expected,
                                                    double timeout_s);
  void Run(std::chrono::milliseconds duration) {
    PollUntil(duration, [] { return false; });
  }
  // From now on, prints a telemetry line at most `rate_hz` times a second.
  void PrintTelemetryAt(double rate_hz);
  void StopPrintingTelemetry() { link_.set_telemetry_handler(nullptr); }

 private:
  Session(std::unique_ptr<drivers::SerialPort> port, const ConnectOptions& options);

  void PrintLogs();

  SteadyClock clock_;
  std::unique_ptr<drivers::SerialPort> port_;
  comms::OpencrLink link_;
};

int ShowInfo(Session& session);
int Monitor(Session& session, double duration_s, double rate_hz);
// Arms and drives for `duration_s`, then stops under control. With `silent_after_s` > 0 the
// Jetson instead stops sending commands after that many seconds and keeps listening, so the
// firmware's command watchdog can be watched taking over.
int Drive(Session& session, float speed_mps, float steering_rad, double duration_s, double rate_hz,
          double silent_after_s);
int EmergencyStop(Session& session, bool clear);
int ListParams(Session& session);
int GetParam(Session& session, const std::string& name);
int SetParam(Session& session, const std::string& name, float value);
int SaveParams(Session& session, bool restore_defaults);

}  // namespace cyclops::tools
