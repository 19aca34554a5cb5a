#pragma once

// One truck's configuration file (config/trucks/*.yaml): who it is, where its OpenCR is, its
// camera and calibration, and which lidar and platoon network it has. Every key is checked;
// an error names the file, the key and the reason.

#include <optional>
#include <string>
#include <vector>

#include "cyclops/common/status.hpp"
#include "cyclops/comms/platoon/dds_config.hpp"
#include "cyclops/drivers/rplidar.hpp"
#include "cyclops/truck/truck_perception.hpp"
#include "cyclops/truck/truck_stack.hpp"

namespace cyclops::apps {

struct TruckProgramConfig {
  truck::TruckStackConfig stack;
  truck::TruckPerceptionConfig perception;
  std::string port;  // the OpenCR's serial port
  int baud_rate = 921600;
  std::string camera_source;  // a device number, a video file, a pipeline, or images:DIR
  double camera_fps = 30.0;
  std::string camera_fourcc = "YUYV";  // the device's pixel format; empty: the driver's choice
  std::string lidar_driver = "none";   // none, or rplidar
  std::string lidar_port;
  int lidar_baud_rate = 256000;
  drivers::RplidarConfig rplidar;
  std::string platoon_transport = "none";  // none, or dds
  comms::platoon::DdsOptions dds;          // dds_config: relative to this file
  std::string credentials;                 // a directory (scripts/platoon-credentials.sh)
  double control_rate_hz = 30.0;
  // A leader without the platoon network may command itself (bench runs).
  std::optional<CenterCommand> local_center;
  // Every file the configuration was read from (a recording names them, with their CRCs).
  std::vector<std::string> files;
};

Result<TruckProgramConfig> LoadTruckConfig(const std::string& path);

// Loads `path` and prints every module's parameters in force as a `params:` mapping that the
// file may carry; the exit status (2, with the reason on stderr, if the file is refused).
int PrintParams(const std::string& path);

}  // namespace cyclops::apps
