#include "cyclops/interfaces/truck_geometry.hpp"

namespace cyclops {

Result<TruckGeometry> ParseTruckGeometry(const ConfigNode& node, TruckGeometry geometry) {
  ConfigReader r(node);
  auto length = [&](const char* key, double& value, double min, double max) {
    value = r.NumberOr(key, value, min, max);
  };
  length("wheelbase_m", geometry.wheelbase_m, 0.05, 2.0);
  length("hitch_offset_m", geometry.hitch_offset_m, -1.0, 1.0);
  length("trailer_length_m", geometry.trailer_length_m, 0.05, 5.0);
  length("tractor_front_m", geometry.tractor_front_m, 0.0, 1.0);
  length("tractor_rear_m", geometry.tractor_rear_m, 0.0, 1.0);
  length("tractor_width_m", geometry.tractor_width_m, 0.02, 1.0);
  length("trailer_front_m", geometry.trailer_front_m, 0.0, 1.0);
  length("trailer_rear_m", geometry.trailer_rear_m, 0.0, 2.0);
  length("trailer_width_m", geometry.trailer_width_m, 0.02, 1.0);
  length("trailer_height_m", geometry.trailer_height_m, 0.02, 1.0);
  length("lidar_forward_m", geometry.lidar_forward_m, -1.0, 2.0);
  if (Status s = r.Finish(); !s.ok()) {
    return s;
  }
  return geometry;
}

}  // namespace cyclops
