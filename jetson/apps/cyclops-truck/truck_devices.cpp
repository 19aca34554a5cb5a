#include "truck_devices.hpp"

#include <utility>

#include "cyclops/comms/platoon/credentials.hpp"
#include "cyclops/comms/platoon/wire.hpp"
#include "cyclops/drivers/camera.hpp"
#include "cyclops/truck/recording.hpp"
#include "replay_command.hpp"

namespace cyclops::apps {
namespace {

namespace platoon = comms::platoon;

// A recording of this program, its metadata naming the truck, its devices and its
// configuration files.
std::optional<StartFailure> OpenRecording(const TruckProgramConfig& config, const std::string& path,
                                          TruckDevices& devices) {
  Result<truck::RecordingMetadata> meta = ConfigFiles(config);
  if (!meta.ok()) {
    return StartFailure{ExitCode::kBadConfiguration, meta.status().message()};
  }
  meta->insert(meta->begin(), {{"origin", "cyclops-truck"},
                               {"truck_id", std::to_string(config.stack.truck_id)},
                               {"port", config.port},
                               {"camera", config.camera_source}});
  Result<truck::RecordingWriter> w = truck::RecordingWriter::Create(path, *meta);
  if (!w.ok()) {
    return StartFailure{ExitCode::kCannotOpen, w.status().message()};
  }
  devices.recording = std::make_unique<truck::FileRecordSink>(std::move(w).value());
  return std::nullopt;
}

std::optional<StartFailure> OpenLidar(const TruckProgramConfig& config, const Clock& clock,
                                      TruckDevices& devices) {
  if (config.lidar_driver != "rplidar") {
    devices.lidar = std::make_unique<cyclops::NoLidar>();
    return std::nullopt;
  }
  auto opened =
      RplidarSource::Open(config.lidar_port, config.rplidar, clock, config.lidar_baud_rate);
  if (!opened.ok()) {
    return StartFailure{ExitCode::kCannotOpen, "lidar: " + opened.status().message()};
  }
  devices.rplidar = opened->get();
  devices.lidar = std::move(opened).value();
  return std::nullopt;
}

// On DDS (secured with the platoon's credentials, when it has them), or the standalone platoon
// of a truck on its own.
std::optional<StartFailure> OpenPlatoon(const TruckProgramConfig& config, const Clock& clock,
                                        TruckDevices& devices) {
  if (config.platoon_transport != "dds") {
    devices.platoon = std::make_unique<cyclops::StandalonePlatoon>(clock, config.local_center);
    return std::nullopt;
  }
  std::shared_ptr<const platoon::PlatoonCredentials> credentials;
  platoon::DdsOptions options = config.dds;
  if (!config.credentials.empty()) {
    auto own = platoon::PlatoonCredentials::Load(config.credentials,
                                                 platoon::TruckName(config.stack.truck_id));
    if (!own.ok()) {
      return StartFailure{ExitCode::kBadConfiguration, "platoon: " + own.status().message()};
    }
    credentials = *own;
    options = platoon::Secured(options, *credentials);
  }
  auto node = platoon::PlatoonNode::Create(options);
  if (!node.ok()) {
    return StartFailure{ExitCode::kCannotOpen, "platoon: " + node.status().message()};
  }
  devices.dds_node = std::move(node).value();
  auto transport = std::make_unique<platoon::DdsPlatoonTransport>(
      *devices.dds_node, clock, config.stack.truck_id, credentials);
  devices.dds = transport.get();
  devices.platoon = std::move(transport);
  return std::nullopt;
}

}  // namespace

std::optional<StartFailure> OpenDevices(const TruckProgramConfig& config, const std::string& record,
                                        const SteadyClock& steady, const Clock& clock,
                                        TruckDevices& devices) {
  drivers::SerialOptions serial;
  serial.baud_rate = config.baud_rate;
  auto port = drivers::SerialPort::Open(config.port, serial, &steady);
  if (!port.ok()) {
    return StartFailure{ExitCode::kCannotOpen, port.status().message()};
  }
  devices.port = std::move(port).value();
  const auto& in = config.perception.camera.intrinsics;
  // The camera stamps frames from its own capture thread: the steady clock, not the latched.
  auto camera = drivers::OpenCamera(
      config.camera_source, {in.width_px, in.height_px, config.camera_fps, config.camera_fourcc},
      steady);
  if (!camera.ok()) {
    return StartFailure{ExitCode::kCannotOpen, camera.status().message()};
  }
  devices.camera = std::move(camera).value();
  auto perception = truck::TruckPerception::Create(config.perception);
  if (!perception.ok()) {
    return StartFailure{ExitCode::kBadConfiguration, perception.status().message()};
  }
  devices.perception.emplace(std::move(perception).value());
  if (!record.empty()) {
    if (auto failed = OpenRecording(config, record, devices)) {
      return failed;
    }
  }
  devices.start = clock.Now();
  if (auto failed = OpenLidar(config, clock, devices)) {
    return failed;
  }
  return OpenPlatoon(config, clock, devices);
}

}  // namespace cyclops::apps
