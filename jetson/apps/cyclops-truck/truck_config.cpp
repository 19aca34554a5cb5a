#include "truck_config.hpp"

#include <filesystem>
#include <iostream>
#include <numbers>

#include "cyclops/common/config.hpp"
#include "cyclops/perception/birds_eye.hpp"
#include "cyclops/perception/lane_detector.hpp"
#include "cyclops/truck/params_loader.hpp"

namespace cyclops::apps {
namespace {

// The perception calibration file (config/perception/*.yaml): the lens, its pose, the view and
// the lane detector's parameters.
Status LoadPerception(const std::string& path, truck::TruckPerceptionConfig& out) {
  const Result<ConfigNode> root = ConfigNode::Load(path);
  if (!root.ok()) {
    return root.status();
  }
  Result<perception::BirdsEyeCalibration> camera = perception::ParseBirdsEyeCalibration(*root);
  if (!camera.ok()) {
    return camera.status();
  }
  Result<perception::LaneDetectorParams> lane =
      perception::ParseLaneDetectorParams(root->Child("lane"));
  if (!lane.ok()) {
    return lane.status();
  }
  out.camera = *camera;
  out.lane = *lane;
  return Status();
}

}  // namespace

Result<TruckProgramConfig> LoadTruckConfig(const std::string& path) {
  const Result<ConfigNode> root = ConfigNode::Load(path);
  if (!root.ok()) {
    return root.status();
  }
  ConfigReader r(*root);
  const auto id = static_cast<std::uint32_t>(r.Number("truck_id", 0, 15));
  TruckProgramConfig c;
  c.stack = truck::TruckStackConfig::ForTruck(id);
  c.stack.predecessor_id =
      static_cast<std::uint32_t>(r.NumberOr("predecessor_id", id > 0 ? id - 1 : 0, 0, 15));
  c.stack.limits.max_reference_mps =
      r.NumberOr("max_speed_mps", c.stack.limits.max_reference_mps,
                 PlatoonLimits::kLowestReferenceMps, PlatoonLimits::kHighestReferenceMps);

  if (const auto link = r.Child("link", true)) {
    ConfigReader l(*link);
    c.port = l.OptionalString("port").value_or("");
    c.baud_rate = static_cast<int>(l.NumberOr("baud", c.baud_rate, 9600, 4'000'000));
    r.Absorb(l.Finish());
  }
  std::string perception_file;
  if (const auto file = r.OptionalString("perception")) {
    perception_file = (std::filesystem::path(path).parent_path() / *file).lexically_normal();
  } else {
    r.Fail("perception", "required: the camera calibration and lane detector file");
  }
  if (const auto camera = r.Child("camera", true)) {
    ConfigReader k(*camera);
    c.camera_source = k.OptionalString("source").value_or("");
    c.camera_fps = k.NumberOr("fps", c.camera_fps, 1.0, 240.0);
    c.camera_fourcc = k.OptionalString("fourcc").value_or(c.camera_fourcc);
    if (!c.camera_fourcc.empty() && c.camera_fourcc.size() != 4) {
      k.Fail("fourcc", "'" + c.camera_fourcc + "' is not a four-character code (YUYV, MJPG)");
    }
    c.perception.health_gates_lane = k.BoolOr("health_check", true);
    r.Absorb(k.Finish());
  }
  if (const auto lidar = r.Child("lidar", true)) {
    ConfigReader k(*lidar);
    c.lidar_driver = k.String("driver");
    if (c.lidar_driver == "rplidar") {
      c.lidar_port = k.String("port");
      c.lidar_baud_rate = static_cast<int>(k.NumberOr("baud", c.lidar_baud_rate, 9600, 4'000'000));
      const std::string mode = k.OptionalString("scan_mode").value_or("express");
      if (mode == "standard") {
        c.rplidar.scan_mode = drivers::RplidarScanMode::kStandard;
      } else if (mode != "express") {
        k.Fail("scan_mode", "'" + mode + "': express or standard");
      }
      constexpr double kDegToRad = std::numbers::pi / 180.0;
      // The original trucks mounted the lidar with its 0 direction backwards.
      c.rplidar.grid.mounting_yaw_rad =
          kDegToRad * k.NumberOr("mounting_yaw_deg", 180.0, -360.0, 360.0);
      c.rplidar.motor_pwm =
          static_cast<std::uint16_t>(k.NumberOr("motor_pwm", c.rplidar.motor_pwm, 0, 1023));
    } else if (k.ok() && c.lidar_driver != "none") {
      k.Fail("driver", "'" + c.lidar_driver + "' is not a lidar driver: none or rplidar");
    }
    r.Absorb(k.Finish());
  }
  if (const auto platoon = r.Child("platoon", true)) {
    ConfigReader k(*platoon);
    c.platoon_transport = k.String("transport");
    if (k.ok() && c.platoon_transport == "dds") {
      c.dds.domain_id = static_cast<std::uint32_t>(k.NumberOr("domain_id", 0, 0, 232));
      if (const auto file = k.OptionalString("dds_config")) {
        c.dds.config = (std::filesystem::path(path).parent_path() / *file).lexically_normal();
        if (!std::filesystem::is_regular_file(c.dds.config)) {
          k.Fail("dds_config", c.dds.config + " is not a file");
        }
      }
      if (const auto dir = k.OptionalString("credentials")) {
        c.credentials = (std::filesystem::path(path).parent_path() / *dir).lexically_normal();
      }
    } else if (k.ok() && c.platoon_transport != "none") {
      k.Fail("transport", "'" + c.platoon_transport + "': none or dds");
    }
    r.Absorb(k.Finish());
  }
  if (const auto center = r.Child("local_center", false)) {
    ConfigReader k(*center);
    CenterCommand command;
    command.target_speed_mps = k.Number("speed_mps", 0.0, PlatoonLimits{}.envelope_speed_mps);
    command.target_gap_m = k.NumberOr("gap_m", command.target_gap_m, 0.2, 5.0);
    if (k.ok() && id != 0) {
      k.Fail("speed_mps", "only the leader (truck_id 0) takes a local centre");
    }
    if (k.ok() && c.platoon_transport != "none") {
      k.Fail("speed_mps",
             "a local centre is for a truck without the platoon network; the "
             "centre is cyclops-center");
    }
    r.Absorb(k.Finish());
    c.local_center = command;
  }
  c.control_rate_hz = r.NumberOr("control_rate_hz", c.control_rate_hz, 5.0, 200.0);
  // Read last, over everything above and the perception file: what it names wins.
  const std::optional<ConfigNode> params = r.Child("params", false);
  if (Status s = r.Finish(); !s.ok()) {
    return s;
  }
  if (Status s = LoadPerception(perception_file, c.perception); !s.ok()) {
    return Status(s.code(), path + ": perception: " + s.message());
  }
  if (id == 0) {
    // The leader brakes for whatever stands in the path it sweeps.
    c.perception.obstacle_path = perception::SweptPathParams{};
  }
  if (params) {
    if (Status s = truck::LoadModuleParams(*params, c.stack, c.perception); !s.ok()) {
      return s;
    }
  }
  c.files = {path, perception_file};
  return c;
}

int PrintParams(const std::string& path) {
  const Result<TruckProgramConfig> c = LoadTruckConfig(path);
  if (!c.ok()) {
    std::cerr << "cyclops-truck: " << c.status().message() << "\n";
    return 2;
  }
  truck::WriteModuleParams(std::cout, c->stack, c->perception);
  return 0;
}

}  // namespace cyclops::apps
