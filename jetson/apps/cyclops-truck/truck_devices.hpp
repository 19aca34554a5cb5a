#pragma once

// What cyclops-truck opens before it drives: the OpenCR's serial port, the camera, perception,
// the recording file, the lidar and the platoon network, in that order. The first that fails
// ends the start with its exit code and one line saying why.

#include <memory>
#include <optional>
#include <string>

#include "cyclops/common/clock.hpp"
#include "cyclops/comms/platoon/dds_node.hpp"
#include "cyclops/comms/platoon/dds_transport.hpp"
#include "cyclops/drivers/serial_port.hpp"
#include "cyclops/interfaces/sources.hpp"
#include "cyclops/truck/file_record_sink.hpp"
#include "cyclops/truck/truck_perception.hpp"
#include "exit_code.hpp"
#include "rplidar_source.hpp"
#include "truck_config.hpp"

namespace cyclops::apps {

struct TruckDevices {
  std::unique_ptr<drivers::SerialPort> port;
  std::unique_ptr<cyclops::CameraSource> camera;
  std::optional<truck::TruckPerception> perception;  // moved into the program
  std::unique_ptr<truck::FileRecordSink> recording;  // with --record
  // The lidar's revolutions count their time from here, as the frames do.
  TimePoint start{};
  std::unique_ptr<cyclops::LidarSource> lidar;
  const RplidarSource* rplidar = nullptr;  // the lidar, when it is an RPLidar
  std::unique_ptr<comms::platoon::PlatoonNode> dds_node;
  std::unique_ptr<cyclops::PlatoonTransport> platoon;
  comms::platoon::DdsPlatoonTransport* dds = nullptr;  // the platoon, on DDS
};

struct StartFailure {
  ExitCode code = ExitCode::kUnexpectedError;
  std::string message;  // what cyclops-truck prints after its name
};

// `steady` stamps what is read on threads of its own (the serial port, the camera); `clock`,
// latched once a cycle, the rest. `record`: the recording's path, or empty.
std::optional<StartFailure> OpenDevices(const TruckProgramConfig& config, const std::string& record,
                                        const SteadyClock& steady, const Clock& clock,
                                        TruckDevices& devices);

}  // namespace cyclops::apps
