// cyclops-truck: the on-truck program. Reads the camera and the lidar, runs perception, the
// truck stack (control and the simplex supervisor) and the OpenCR link, and talks to the
// platoon; logs every mode change with its cause; on SIGINT or SIGTERM stops the truck, waits
// for the firmware to acknowledge that it stands disarmed, and exits. With --record it records
// every input and output; --replay FILE replays such a recording offline and checks that
// perception and control reproduce every output bit for bit.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <variant>

#include "camera_preview.hpp"
#include "cyclops/common/clock.hpp"
#include "cyclops/comms/opencr_link.hpp"
#include "cyclops/comms/platoon/dds_transport.hpp"
#include "cyclops/interfaces/sources.hpp"
#include "cyclops/perception/mat_image.hpp"
#include "cyclops/truck/file_record_sink.hpp"
#include "cyclops/truck/truck_program.hpp"
#include "cyclops/truck/truck_stack.hpp"
#include "event_log.hpp"
#include "exit_code.hpp"
#include "replay_command.hpp"
#include "rplidar_source.hpp"
#include "truck_config.hpp"
#include "truck_devices.hpp"

namespace {

using cyclops::Duration;
using cyclops::TimePoint;
using cyclops::ToSeconds;
using cyclops::apps::ExitCode;
namespace apps = cyclops::apps;
namespace truck = cyclops::truck;

std::atomic<bool> g_stop{false};

void OnSignal(int /*signal*/) {
  g_stop = true;
}

struct Options {
  std::string config;
  bool print_params = false;
  std::string port;
  std::string camera;
  std::string lidar;
  double duration_s = 0.0;
  double shutdown_timeout_s = 8.0;
  double status_period_s = 5.0;
  std::string log_format = "text";
  std::string record;
  std::string replay;
  std::string platoon;
  int dds_domain = -1;
  std::string dds_config;
  std::string credentials;
  double preview_hz = 2.0;
};

// The command line's overrides of the configuration file; a refusal says which key is missing.
std::optional<std::string> ApplyOverrides(const Options& o, apps::TruckProgramConfig& config) {
  if (!o.port.empty()) {
    config.port = o.port;
  }
  if (!o.camera.empty()) {
    config.camera_source = o.camera;
  }
  if (o.lidar == "none") {
    config.lidar_driver = "none";
  } else if (!o.lidar.empty()) {
    config.lidar_driver = "rplidar";
    config.lidar_port = o.lidar;
  }
  if (!o.platoon.empty()) {
    config.platoon_transport = o.platoon;
    if (o.platoon == "dds") {
      config.local_center.reset();  // the centre is cyclops-center now
    }
  }
  if (o.dds_domain >= 0) {
    config.dds.domain_id = static_cast<std::uint32_t>(o.dds_domain);
  }
  if (!o.dds_config.empty()) {
    config.dds.config = o.dds_config;
  }
  if (!o.credentials.empty()) {
    config.credentials = o.credentials;
  }
  if (config.port.empty()) {
    return o.config + ": link.port: required (or --port)";
  }
  if (config.camera_source.empty()) {
    return o.config + ": camera.source: required (or --camera)";
  }
  return std::nullopt;
}

void LogStart(apps::EventLog& log, const apps::TruckProgramConfig& config) {
  log.Info("start", {{"truck", std::to_string(config.stack.truck_id)},
                     {"port", config.port},
                     {"camera", config.camera_source},
                     {"lidar", config.lidar_driver},
                     {"platoon", config.platoon_transport == "dds"
                                     ? "dds domain " + std::to_string(config.dds.domain_id)
                                     : config.platoon_transport}});
  if (config.lidar_driver == "none") {
    log.Warn("no_lidar", {{"effect", "the supervisor sees a lost lidar: the truck stays stopped"}});
  }
}

// The program's cycles, from the first until the stop is acknowledged or given up on: the link
// polled every millisecond (its session makes the handshake with the firmware, and keeps it),
// and at the control rate perception, the platoon's messages, a control step and the log lines
// it owes.
class ControlLoop {
 public:
  ControlLoop(const Options& o, const apps::TruckProgramConfig& config, apps::TruckDevices& devices,
              truck::TruckProgram& program, cyclops::LatchedClock& clock, apps::EventLog& log)
      : o_(o),
        devices_(devices),
        program_(program),
        stack_(program.stack()),
        clock_(clock),
        log_(log),
        period_(std::chrono::duration_cast<Duration>(
            std::chrono::duration<double>(1.0 / config.control_rate_hz))),
        next_cycle_(devices.start),
        link_state_(stack_.link().state()) {}

  ExitCode Run() {
    while (true) {
      clock_.Latch();
      program_.Poll();  // the link session (handshake, telemetry, commands due)
      const TimePoint now = clock_.Now();
      LogLinkChange();
      if (const std::optional<ExitCode> stopped = Shutdown(now)) {
        return *stopped;
      }
      if (now < next_cycle_) {
        // The link is polled at least every millisecond, whatever the control rate.
        std::this_thread::sleep_for(
            std::min<Duration>(next_cycle_ - now, std::chrono::milliseconds(1)));
        continue;
      }
      next_cycle_ += period_;
      if (next_cycle_ < now) {
        next_cycle_ = now + period_;  // overran: skip, never burst
      }
      Cycle(now);
    }
  }

 private:
  void LogLinkChange() {
    if (stack_.link().state() != link_state_) {
      link_state_ = stack_.link().state();
      log_.Info("link", {{"state", cyclops::comms::ToString(link_state_)},
                         {"detail", stack_.link().status_message()}});
    }
  }

  // Begins the stop on a signal or when the duration is up; the exit code once the firmware
  // acknowledged it, is gone, or the timeout passed.
  std::optional<ExitCode> Shutdown(TimePoint now) {
    const bool time_up = o_.duration_s > 0.0 && ToSeconds(now - devices_.start) >= o_.duration_s;
    if ((g_stop || time_up) && !shutdown_since_) {
      shutdown_since_ = now;
      program_.BeginShutdown();
      log_.Info("shutdown", {{"reason", g_stop ? "signal" : "duration"}});
    }
    if (!shutdown_since_) {
      return std::nullopt;
    }
    if (stack_.shutdown_acknowledged() ||
        stack_.link().state() != cyclops::comms::LinkState::kConnected) {
      const bool acknowledged = stack_.shutdown_acknowledged();
      log_.Info("stopped", {{"acknowledged", acknowledged ? "yes" : "no"},
                            {"detail", acknowledged ? "the firmware stands disarmed"
                                                    : "the firmware is not connected"}});
      return acknowledged ? ExitCode::kOk : ExitCode::kStopNotAcknowledged;
    }
    if (ToSeconds(now - *shutdown_since_) > o_.shutdown_timeout_s) {
      log_.Warn("stopped", {{"acknowledged", "no"}, {"detail", "timed out"}});
      return ExitCode::kStopNotAcknowledged;
    }
    return std::nullopt;
  }

  void Cycle(TimePoint now) {
    Perceive();
    for (const cyclops::PlatoonMessage& m : devices_.platoon->Receive()) {
      if (const auto* command = std::get_if<cyclops::CenterCommand>(&m)) {
        program_.OnCenter(*command);
      } else {
        program_.OnPlatoonState(std::get<cyclops::PlatoonState>(m));
      }
    }
    program_.ControlStep(ToSeconds(period_));
    if (devices_.recording && !devices_.recording->status().ok() && !recording_failed_) {
      recording_failed_ = true;  // the truck drives on; its recording stops here
      log_.Warn("recording", {{"error", devices_.recording->status().message()}});
    }
    devices_.platoon->Publish(stack_.state());
    if (preview_) {
      if (auto jpeg = preview_->Take(); jpeg && devices_.dds != nullptr) {
        (void)devices_.dds->PublishPreview(*jpeg);  // best effort, as its topic
      }
    }
    if (!status_at_ || now >= *status_at_) {
      // The state it boots in, then now and then: a mode that never changes says why too.
      status_at_ = now + std::chrono::duration_cast<Duration>(
                             std::chrono::duration<double>(o_.status_period_s));
      LogStatus();
    }
    LogTransitions();
  }

  // The centre's picture of the lane, a few times a second, on the platoon network.
  void OfferPreview(const cv::Mat& image) {
    const cyclops::truck::TruckPerception* perception = program_.perception();
    if (devices_.dds == nullptr || o_.preview_hz <= 0.0 || perception == nullptr ||
        perception->lane_view() == nullptr) {
      return;
    }
    const TimePoint now = clock_.Now();
    if (!preview_) {
      preview_.emplace(apps::CameraPreviewOptions{o_.preview_hz}, *perception->lane_view());
    }
    if (preview_->Due(now)) {
      if (auto input = perception->CaptureLaneOverlay(image)) {
        preview_->Offer(now, std::move(*input));
      }
    }
  }

  // The camera's frame, if a new one came, and the lidar's completed revolutions.
  void Perceive() {
    auto frame = devices_.camera->Grab();
    if (!frame.ok()) {
      if (frame.status().message() != camera_error_) {
        camera_error_ = frame.status().message();
        log_.Warn("camera", {{"error", camera_error_}});
      }
    } else if (frame->has_value()) {
      camera_error_.clear();
      const cv::Mat image = cyclops::perception::MatView((*frame)->image);
      (void)program_.OnFrame(image, (*frame)->stamp, stack_.measured_speed_mps());
      OfferPreview(image);
    }
    for (const cyclops::LidarRevolution& scan : devices_.lidar->Take()) {
      (void)program_.OnScan(scan.angle_min_rad, scan.angle_increment_rad, scan.ranges_m,
                            scan.stamp);
    }
    const apps::RplidarSource* rplidar = devices_.rplidar;
    if (rplidar != nullptr && rplidar->driver().state() != lidar_state_) {
      lidar_state_ = rplidar->driver().state();
      log_.Info("lidar", {{"state", cyclops::drivers::ToString(*lidar_state_)},
                          {"detail", rplidar->driver().reason()}});
    }
  }

  void LogStatus() {
    const cyclops::control::SupervisorDecision& d = stack_.decision();
    const cyclops::CameraCounters frames = devices_.camera->counters();
    const cyclops::comms::platoon::DdsPlatoonTransport* dds = devices_.dds;
    std::string stop_asked_by;
    for (const std::uint32_t member : stack_.stop_requesters()) {
      stop_asked_by += (stop_asked_by.empty() ? "" : ",") + std::to_string(member);
    }
    log_.Info(
        "status",
        {{"mode", cyclops::ToString(d.mode)},
         {"cause", cyclops::FaultNames(d.cause)},
         {"faults", cyclops::FaultNames(d.faults)},
         {"stop_asked_by", stop_asked_by.empty() ? "-" : stop_asked_by},
         {"speed_mps", std::to_string(stack_.measured_speed_mps())},
         {"lane", cyclops::perception::ToString(program_.perception()->lane().state)},
         {"frames", std::to_string(frames.delivered)},
         {"frames_skipped", std::to_string(frames.skipped)},
         {"frames_dropped", std::to_string(frames.dropped)},
         {"v2v_in", std::to_string(dds != nullptr ? dds->counters().states_accepted : 0)},
         {"v2v_age_ms", std::to_string(static_cast<int>(
                            std::lround(stack_.predecessor_latency().age_s() * 1e3)))},
         {"commands_in", std::to_string(dds != nullptr ? dds->counters().commands_accepted : 0)},
         {"v2v_rejected", std::to_string(dds != nullptr ? dds->counters().rejected : 0)},
         {"unauthenticated",
          std::to_string(dds != nullptr ? dds->counters().unauthenticated : 0)}});
  }

  void LogTransitions() {
    const auto& transitions = stack_.transitions();
    for (; transitions_logged_ < transitions.size(); ++transitions_logged_) {
      const cyclops::control::ModeTransition& t = transitions[transitions_logged_];
      log_.Info("mode", {{"from", cyclops::ToString(t.from)},
                         {"to", cyclops::ToString(t.to)},
                         {"cause", cyclops::FaultNames(t.cause)},
                         {"speed_mps", std::to_string(stack_.measured_speed_mps())}});
    }
  }

  const Options& o_;
  apps::TruckDevices& devices_;
  truck::TruckProgram& program_;
  const truck::TruckStack& stack_;
  cyclops::LatchedClock& clock_;
  apps::EventLog& log_;
  const Duration period_;
  TimePoint next_cycle_;
  std::optional<TimePoint> shutdown_since_;
  cyclops::comms::LinkState link_state_;
  std::size_t transitions_logged_ = 0;
  std::string camera_error_;
  std::optional<cyclops::drivers::RplidarState> lidar_state_;
  std::optional<TimePoint> status_at_;
  bool recording_failed_ = false;
  std::optional<apps::CameraPreview> preview_;
};

// Every way out of a drive closes the recording and says what it holds.
ExitCode Finish(ExitCode code, truck::FileRecordSink* recording, apps::EventLog& log) {
  if (recording != nullptr) {
    const cyclops::Status closed = recording->Close();
    log.Info("recording", {{"path", recording->path()},
                           {"records", std::to_string(recording->records())},
                           {"bytes", std::to_string(recording->bytes())},
                           {"status", closed.ok() ? "complete" : closed.message()}});
  }
  return code;
}

ExitCode Refuse(ExitCode code, const std::string& why) {
  std::fprintf(stderr, "cyclops-truck: %s\n", why.c_str());
  return code;
}

// The configuration loaded (or a replay of a recording), the devices opened, the program
// driven until it stops.
ExitCode Run(const Options& o) {
  const auto logger = apps::MakeLogger(o.log_format);
  apps::EventLog log(logger, o.log_format == "json");
  cyclops::Result<apps::TruckProgramConfig> loaded = apps::LoadTruckConfig(o.config);
  if (!loaded.ok()) {
    return Refuse(ExitCode::kBadConfiguration, loaded.status().message());
  }
  apps::TruckProgramConfig config = std::move(loaded).value();
  if (!o.replay.empty()) {
    return apps::ReplayCommand(o.replay, config);
  }
  if (const std::optional<std::string> missing = ApplyOverrides(o, config)) {
    return Refuse(ExitCode::kBadConfiguration, *missing);
  }

  // The program acts on one instant per cycle (and a recording of it replays exactly).
  cyclops::SteadyClock steady;
  cyclops::LatchedClock clock(steady);
  apps::TruckDevices devices;
  if (const std::optional<apps::StartFailure> failed =
          apps::OpenDevices(config, o.record, steady, clock, devices)) {
    return Refuse(failed->code, failed->message);
  }
  truck::TruckProgram program(config.stack, std::move(devices.perception), *devices.port, clock,
                              devices.recording.get());
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  LogStart(log, config);
  const ExitCode stopped = ControlLoop(o, config, devices, program, clock, log).Run();
  return Finish(stopped, devices.recording.get(), log);
}

int Main(int argc, char** argv) {
  CLI::App app{
      "The on-truck program: perception, control, the simplex supervisor and the OpenCR link.",
      "cyclops-truck"};
  Options o;
  app.add_option("--config", o.config, "The truck's configuration (config/trucks/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--port", o.port, "The OpenCR's serial port (overrides link.port)");
  app.add_option("--camera", o.camera,
                 "Camera: a device number, a video file, a GStreamer pipeline, images:DIR, or "
                 "sim:SOCKET (cyclops-sim serve) "
                 "(overrides camera.source)");
  app.add_option("--lidar", o.lidar,
                 "The RPLidar's serial port (overrides lidar.port), or none to run without");
  app.add_option("--duration", o.duration_s, "Stop after this many seconds (0: until a signal)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--shutdown-timeout", o.shutdown_timeout_s,
                 "Seconds to wait for the firmware to acknowledge the stop")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--status-period", o.status_period_s, "Seconds between status lines")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--camera-preview-hz", o.preview_hz,
                 "Lane pictures a second for the control centre's viewers, on the platoon "
                 "network (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--record", o.record,
                 "Record every input and output in FILE (replay it with --replay)");
  app.add_option("--replay", o.replay,
                 "Replay a recording offline (no port, no camera) and check every output bit for "
                 "bit; exit 5 if one differs")
      ->check(CLI::ExistingFile);
  app.add_option("--platoon", o.platoon,
                 "The platoon network: none or dds (overrides platoon.transport)")
      ->check(CLI::IsMember({"none", "dds"}));
  app.add_option("--dds-domain", o.dds_domain,
                 "The DDS domain of this platoon, 0..232 (overrides platoon.domain_id)")
      ->check(CLI::Range(0, 232));
  app.add_option("--dds-config", o.dds_config,
                 "A Cyclone DDS configuration file (overrides platoon.dds_config)")
      ->check(CLI::ExistingFile);
  app.add_option("--credentials", o.credentials,
                 "The platoon's credentials directory (overrides platoon.credentials): sign "
                 "this truck's state, accept only authentic states and commands")
      ->check(CLI::ExistingDirectory);
  app.add_option("--log-format", o.log_format, "text or json")
      ->capture_default_str()
      ->check(CLI::IsMember({"text", "json"}));
  app.add_flag("--print-params", o.print_params,
               "Print every module's parameters in force (YAML, the file's `params:`) and exit");
  app.footer(cyclops::apps::kExitCodesHelp);
  CLI11_PARSE(app, argc, argv);
  if (o.print_params) {
    return cyclops::apps::PrintParams(o.config);
  }
  return cyclops::apps::ToInt(Run(o));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cyclops-truck: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "cyclops-truck: unexpected error\n");
  }
  return cyclops::apps::ToInt(cyclops::apps::ExitCode::kUnexpectedError);
}
