// cyclops-truck: the on-truck program. Reads the camera and the lidar, runs perception, the
// truck stack (control and the simplex supervisor) and the OpenCR link, and talks to the
// platoon; logs every mode change with its cause; on SIGINT or SIGTERM stops the truck, waits
// for the firmware to acknowledge that it stands disarmed, and exits. With --record it records
// every input and output; --replay FILE replays such a recording offline and checks that
// perception and control reproduce every output bit for bit.

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <variant>

#include "cyclops/comms/opencr_link.hpp"
#include "cyclops/comms/platoon/dds_transport.hpp"
#include "cyclops/drivers/camera.hpp"
#include "cyclops/drivers/serial_port.hpp"
#include "cyclops/truck/file_record_sink.hpp"
#include "cyclops/truck/recording.hpp"
#include "cyclops/truck/replay.hpp"
#include "cyclops/truck/sources.hpp"
#include "cyclops/truck/truck_perception.hpp"
#include "cyclops/truck/truck_program.hpp"
#include "cyclops/truck/truck_stack.hpp"
#include "rplidar_source.hpp"
#include "truck_config.hpp"

namespace {

using cyclops::Duration;
using cyclops::TimePoint;
namespace truck = cyclops::truck;

std::atomic<bool> g_stop{false};

void OnSignal(int /*signal*/) {
  g_stop = true;
}

double Seconds(Duration d) {
  return std::chrono::duration<double>(d).count();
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
};

// The configuration files and their CRCs, as a recording's metadata names them.
cyclops::Result<cyclops::truck::RecordingMetadata> ConfigFiles(
    const cyclops::apps::TruckProgramConfig& config) {
  cyclops::truck::RecordingMetadata files;
  for (std::size_t i = 0; i < config.files.size(); ++i) {
    const cyclops::Result<std::uint32_t> crc = cyclops::truck::FileCrc32(config.files[i]);
    if (!crc.ok()) {
      return crc.status();
    }
    files.emplace_back(
        "file" + std::to_string(i),
        std::filesystem::absolute(config.files[i]).string() + " " + std::to_string(*crc));
  }
  return files;
}

// Exit codes: 0 every output reproduced, 5 a divergence, 2 a recording or configuration that
// does not fit.
int ReplayCommand(const std::string& path, const cyclops::apps::TruckProgramConfig& config) {
  cyclops::Result<cyclops::truck::RecordingReader> reader =
      cyclops::truck::RecordingReader::Open(path);
  if (!reader.ok()) {
    std::fprintf(stderr, "cyclops-truck: %s\n", reader.status().message().c_str());
    return 2;
  }
  if (reader->Meta("origin") != "cyclops-truck") {
    std::fprintf(stderr, "cyclops-truck: %s: not a cyclops-truck recording\n", path.c_str());
    return 2;
  }
  const cyclops::Result<cyclops::truck::RecordingMetadata> files = ConfigFiles(config);
  if (!files.ok()) {
    std::fprintf(stderr, "cyclops-truck: %s\n", files.status().message().c_str());
    return 2;
  }
  for (const auto& [key, value] : *files) {
    if (reader->Meta(key) != value) {
      std::fprintf(stderr,
                   "cyclops-truck: %s: recorded with %s, not %s: a replay would run another "
                   "program\n",
                   path.c_str(), reader->Meta(key).c_str(), value.c_str());
      return 2;
    }
  }
  const cyclops::truck::ProgramFactory make =
      [&config](cyclops::ByteStream& link, const cyclops::Clock& clock, truck::RecordSink* sink) {
        return truck::TruckProgram::Create(config.stack, config.perception, link, clock, sink);
      };
  const cyclops::Result<truck::ReplayReport> r = cyclops::truck::Replay(*reader, make);
  if (!r.ok()) {
    std::fprintf(stderr, "cyclops-truck: %s: %s\n", path.c_str(), r.status().message().c_str());
    return 2;
  }
  std::printf("%s: %llu inputs (%llu frames, %llu scans, %llu control cycles)", path.c_str(),
              static_cast<unsigned long long>(r->inputs),
              static_cast<unsigned long long>(r->frames), static_cast<unsigned long long>(r->scans),
              static_cast<unsigned long long>(r->control_steps));
  if (!r->identical) {
    std::printf("; DIVERGED after %llu identical outputs: %s\n",
                static_cast<unsigned long long>(r->outputs_compared), r->divergence.c_str());
    return 5;
  }
  std::printf("; bit-exact: %llu outputs identical%s\n",
              static_cast<unsigned long long>(r->outputs_compared),
              r->truncated ? " (the recording ends in a torn record)" : "");
  return 0;
}

std::shared_ptr<spdlog::logger> MakeLogger(const std::string& format) {
  auto logger = spdlog::stdout_logger_st("cyclops-truck");
  // One event per line: key=value pairs, or a JSON object for log shippers.
  logger->set_pattern(format == "json" ? R"({"t":"%Y-%m-%dT%H:%M:%S.%e","level":"%l",%v})"
                                       : "%Y-%m-%d %H:%M:%S.%e %l %v");
  logger->flush_on(spdlog::level::info);
  return logger;
}

// One event: "event=name k=v ..." as text, or "\"event\":\"name\",\"k\":\"v\"" as JSON fields.
class EventLog {
 public:
  EventLog(std::shared_ptr<spdlog::logger> logger, bool json)
      : logger_(std::move(logger)), json_(json) {}
  void Info(const std::string& event,
            std::initializer_list<std::pair<const char*, std::string>> fields) {
    logger_->info(Format(event, fields));
  }
  void Warn(const std::string& event,
            std::initializer_list<std::pair<const char*, std::string>> fields) {
    logger_->warn(Format(event, fields));
  }

 private:
  std::string Format(const std::string& event,
                     std::initializer_list<std::pair<const char*, std::string>> fields) const {
    std::string out = json_ ? "\"event\":\"" + event + "\"" : "event=" + event;
    for (const auto& [key, value] : fields) {
      out += json_ ? ",\"" + std::string(key) + "\":\"" + Escaped(value) + "\""
                   : " " + std::string(key) + "=" + (value.empty() ? "-" : value);
    }
    return out;
  }
  // JSON string escaping: quotes, backslashes and control characters (a device's error
  // message may hold a newline).
  static std::string Escaped(const std::string& s) {
    std::string out;
    for (const char c : s) {
      if (c == '"' || c == '\\') {
        out += '\\';
        out += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        std::array<char, 8> hex{};
        std::snprintf(hex.data(), hex.size(), "\\u%04x", static_cast<unsigned>(c));
        out += hex.data();
      } else {
        out += c;
      }
    }
    return out;
  }

  std::shared_ptr<spdlog::logger> logger_;
  bool json_;
};

int Run(const Options& o) {
  const auto logger = MakeLogger(o.log_format);
  EventLog log(logger, o.log_format == "json");
  cyclops::Result<cyclops::apps::TruckProgramConfig> loaded =
      cyclops::apps::LoadTruckConfig(o.config);
  if (!loaded.ok()) {
    std::fprintf(stderr, "cyclops-truck: %s\n", loaded.status().message().c_str());
    return 2;
  }
  cyclops::apps::TruckProgramConfig config = std::move(loaded).value();
  if (!o.replay.empty()) {
    return ReplayCommand(o.replay, config);
  }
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
    std::fprintf(stderr, "cyclops-truck: %s: link.port: required (or --port)\n", o.config.c_str());
    return 2;
  }
  if (config.camera_source.empty()) {
    std::fprintf(stderr, "cyclops-truck: %s: camera.source: required (or --camera)\n",
                 o.config.c_str());
    return 2;
  }

  // The program acts on one instant per cycle (and a recording of it replays exactly).
  cyclops::SteadyClock steady;
  cyclops::LatchedClock clock(steady);
  cyclops::drivers::SerialOptions serial;
  serial.baud_rate = config.baud_rate;
  auto port = cyclops::drivers::SerialPort::Open(config.port, serial, &steady);
  if (!port.ok()) {
    std::fprintf(stderr, "cyclops-truck: %s\n", port.status().message().c_str());
    return 3;
  }
  const auto& in = config.perception.camera.intrinsics;
  // The camera stamps frames from its own capture thread: the steady clock, not the latched.
  auto camera = cyclops::drivers::OpenCamera(
      config.camera_source, {in.width_px, in.height_px, config.camera_fps, config.camera_fourcc},
      steady);
  if (!camera.ok()) {
    std::fprintf(stderr, "cyclops-truck: %s\n", camera.status().message().c_str());
    return 3;
  }
  auto perception = truck::TruckPerception::Create(config.perception);
  if (!perception.ok()) {
    std::fprintf(stderr, "cyclops-truck: %s\n", perception.status().message().c_str());
    return 2;
  }
  std::unique_ptr<truck::FileRecordSink> recording;
  if (!o.record.empty()) {
    cyclops::Result<truck::RecordingMetadata> meta = ConfigFiles(config);
    if (!meta.ok()) {
      std::fprintf(stderr, "cyclops-truck: %s\n", meta.status().message().c_str());
      return 2;
    }
    meta->insert(meta->begin(), {{"origin", "cyclops-truck"},
                                 {"truck_id", std::to_string(config.stack.truck_id)},
                                 {"port", config.port},
                                 {"camera", config.camera_source}});
    cyclops::Result<truck::RecordingWriter> w = truck::RecordingWriter::Create(o.record, *meta);
    if (!w.ok()) {
      std::fprintf(stderr, "cyclops-truck: %s\n", w.status().message().c_str());
      return 3;
    }
    recording = std::make_unique<truck::FileRecordSink>(std::move(w).value());
  }
  // The lidar's revolutions count their time from here, as the frames do.
  const TimePoint start = clock.Now();
  std::unique_ptr<truck::LidarSource> lidar;
  const cyclops::apps::RplidarSource* rplidar = nullptr;
  if (config.lidar_driver == "rplidar") {
    auto opened = cyclops::apps::RplidarSource::Open(config.lidar_port, config.rplidar, clock,
                                                     start, config.lidar_baud_rate);
    if (!opened.ok()) {
      std::fprintf(stderr, "cyclops-truck: lidar: %s\n", opened.status().message().c_str());
      return 3;
    }
    rplidar = opened->get();
    lidar = std::move(opened).value();
  } else {
    lidar = std::make_unique<truck::NoLidar>();
  }
  std::unique_ptr<cyclops::comms::platoon::PlatoonNode> dds_node;
  std::unique_ptr<truck::PlatoonTransport> platoon_transport;
  const cyclops::comms::platoon::DdsPlatoonTransport* dds = nullptr;
  if (config.platoon_transport == "dds") {
    std::shared_ptr<const cyclops::comms::platoon::PlatoonCredentials> credentials;
    cyclops::comms::platoon::DdsOptions dds_options = config.dds;
    if (!config.credentials.empty()) {
      auto own = cyclops::comms::platoon::PlatoonCredentials::Load(
          config.credentials, cyclops::comms::platoon::TruckName(config.stack.truck_id));
      if (!own.ok()) {
        std::fprintf(stderr, "cyclops-truck: platoon: %s\n", own.status().message().c_str());
        return 2;
      }
      credentials = *own;
      dds_options = cyclops::comms::platoon::Secured(dds_options, *credentials);
    }
    auto node = cyclops::comms::platoon::PlatoonNode::Create(dds_options);
    if (!node.ok()) {
      std::fprintf(stderr, "cyclops-truck: platoon: %s\n", node.status().message().c_str());
      return 3;
    }
    dds_node = std::move(node).value();
    auto transport = std::make_unique<cyclops::comms::platoon::DdsPlatoonTransport>(
        *dds_node, clock, config.stack.truck_id, credentials);
    dds = transport.get();
    platoon_transport = std::move(transport);
  } else {
    platoon_transport = std::make_unique<truck::StandalonePlatoon>(clock, config.local_center);
  }
  truck::PlatoonTransport& platoon = *platoon_transport;
  truck::TruckProgram program(config.stack, std::move(perception).value(), **port, clock,
                              recording.get());
  const truck::TruckStack& stack = program.stack();
  bool recording_failed = false;
  // Every way out closes the recording and says what it holds.
  const auto finish = [&](int code) {
    if (recording) {
      const cyclops::Status closed = recording->Close();
      log.Info("recording", {{"path", recording->path()},
                             {"records", std::to_string(recording->records())},
                             {"bytes", std::to_string(recording->bytes())},
                             {"status", closed.ok() ? "complete" : closed.message()}});
    }
    return code;
  };

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const std::uint32_t id = config.stack.truck_id;
  log.Info("start", {{"truck", std::to_string(id)},
                     {"port", config.port},
                     {"camera", config.camera_source},
                     {"lidar", config.lidar_driver},
                     {"platoon", config.platoon_transport == "dds"
                                     ? "dds domain " + std::to_string(config.dds.domain_id)
                                     : config.platoon_transport}});
  if (config.lidar_driver == "none") {
    log.Warn("no_lidar", {{"effect", "the supervisor sees a lost lidar: the truck stays stopped"}});
  }

  const Duration period = std::chrono::duration_cast<Duration>(
      std::chrono::duration<double>(1.0 / config.control_rate_hz));
  TimePoint next_cycle = start;
  std::optional<TimePoint> shutdown_since;
  cyclops::comms::LinkState link_state = stack.link().state();
  std::size_t transitions_logged = 0;
  std::string camera_error;
  std::optional<cyclops::drivers::RplidarState> lidar_state;
  std::optional<TimePoint> status_at;
  while (true) {
    clock.Latch();
    program.Poll();  // the link session (handshake, telemetry, commands due)
    const TimePoint now = clock.Now();
    if (stack.link().state() != link_state) {
      link_state = stack.link().state();
      log.Info("link", {{"state", cyclops::comms::ToString(link_state)},
                        {"detail", stack.link().status_message()}});
    }
    const bool time_up = o.duration_s > 0.0 && Seconds(now - start) >= o.duration_s;
    if ((g_stop || time_up) && !shutdown_since) {
      shutdown_since = now;
      program.BeginShutdown();
      log.Info("shutdown", {{"reason", g_stop ? "signal" : "duration"}});
    }
    if (shutdown_since) {
      if (stack.shutdown_acknowledged() ||
          stack.link().state() != cyclops::comms::LinkState::kConnected) {
        const bool acknowledged = stack.shutdown_acknowledged();
        log.Info("stopped", {{"acknowledged", acknowledged ? "yes" : "no"},
                             {"detail", acknowledged ? "the firmware stands disarmed"
                                                     : "the firmware is not connected"}});
        return finish(acknowledged ? 0 : 4);
      }
      if (Seconds(now - *shutdown_since) > o.shutdown_timeout_s) {
        log.Warn("stopped", {{"acknowledged", "no"}, {"detail", "timed out"}});
        return finish(4);
      }
    }
    if (now < next_cycle) {
      // The link is polled at least every millisecond, whatever the control rate.
      std::this_thread::sleep_for(
          std::min<Duration>(next_cycle - now, std::chrono::milliseconds(1)));
      continue;
    }
    next_cycle += period;
    if (next_cycle < now) {
      next_cycle = now + period;  // overran: skip, never burst
    }

    // Perception.
    const double t_s = Seconds(now - start);
    auto frame = (*camera)->Grab();
    if (!frame.ok()) {
      if (frame.status().message() != camera_error) {
        camera_error = frame.status().message();
        log.Warn("camera", {{"error", camera_error}});
      }
    } else if (frame->has_value()) {
      camera_error.clear();
      (void)program.OnFrame((*frame)->image, t_s, (*frame)->stamp, stack.measured_speed_mps());
    }
    for (const truck::LidarRevolution& scan : lidar->Take()) {
      (void)program.OnScan(scan.t_s, scan.angle_min_rad, scan.angle_increment_rad, scan.ranges_m,
                           scan.stamp);
    }
    if (rplidar != nullptr && rplidar->driver().state() != lidar_state) {
      lidar_state = rplidar->driver().state();
      log.Info("lidar", {{"state", cyclops::drivers::ToString(*lidar_state)},
                         {"detail", rplidar->driver().reason()}});
    }
    for (const truck::PlatoonMessage& m : platoon.Receive()) {
      if (const auto* command = std::get_if<truck::CenterCommand>(&m)) {
        program.OnCenter(*command);
      } else {
        program.OnPlatoonState(std::get<truck::PlatoonState>(m));
      }
    }

    program.ControlStep(Seconds(period));
    if (recording && !recording->status().ok() && !recording_failed) {
      recording_failed = true;  // the truck drives on; its recording stops here
      log.Warn("recording", {{"error", recording->status().message()}});
    }
    platoon.Publish(stack.state());
    const cyclops::control::SupervisorDecision& d = stack.decision();
    if (!status_at || now >= *status_at) {
      // The state it boots in, then now and then: a mode that never changes says why too.
      status_at = now + std::chrono::duration_cast<Duration>(
                            std::chrono::duration<double>(o.status_period_s));
      const truck::CameraCounters frames = (*camera)->counters();
      std::string stop_asked_by;
      for (const std::uint32_t member : stack.stop_requesters()) {
        stop_asked_by += (stop_asked_by.empty() ? "" : ",") + std::to_string(member);
      }
      log.Info(
          "status",
          {{"mode", truck::ToString(d.mode)},
           {"cause", truck::FaultNames(d.cause)},
           {"faults", truck::FaultNames(d.faults)},
           {"stop_asked_by", stop_asked_by.empty() ? "-" : stop_asked_by},
           {"speed_mps", std::to_string(stack.measured_speed_mps())},
           {"lane", cyclops::perception::ToString(program.perception()->lane().state)},
           {"frames", std::to_string(frames.delivered)},
           {"frames_skipped", std::to_string(frames.skipped)},
           {"frames_dropped", std::to_string(frames.dropped)},
           {"v2v_in", std::to_string(dds != nullptr ? dds->counters().states_accepted : 0)},
           {"v2v_age_ms", std::to_string(static_cast<int>(
                              std::lround(stack.predecessor_latency().age_s() * 1e3)))},
           {"commands_in", std::to_string(dds != nullptr ? dds->counters().commands_accepted : 0)},
           {"v2v_rejected", std::to_string(dds != nullptr ? dds->counters().rejected : 0)},
           {"unauthenticated",
            std::to_string(dds != nullptr ? dds->counters().unauthenticated : 0)}});
    }
    const auto& transitions = stack.transitions();
    for (; transitions_logged < transitions.size(); ++transitions_logged) {
      const cyclops::control::ModeTransition& t = transitions[transitions_logged];
      log.Info("mode", {{"from", truck::ToString(t.from)},
                        {"to", truck::ToString(t.to)},
                        {"cause", truck::FaultNames(t.cause)},
                        {"speed_mps", std::to_string(stack.measured_speed_mps())}});
    }
  }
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
  CLI11_PARSE(app, argc, argv);
  if (o.print_params) {
    return cyclops::apps::PrintParams(o.config);
  }
  return Run(o);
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
  return 1;
}
