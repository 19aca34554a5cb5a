#pragma once

// A scene for the emulated RPLidar, in the robot's frame (x forward, y left, from the lidar):
// a box, such as the rear of the preceding truck's trailer, and optionally a ring of wall
// around everything. Rays are cast with the simulator's lidar ray caster.

#include <vector>

#include "cyclops/sim/lidar.hpp"
#include "scan_source.hpp"

namespace cyclops::drivers::rplidar::emulator {

struct BoxSceneConfig {
  double distance_m = 1.0;     // from the lidar to the box's near face, straight ahead
  double lateral_m = 0.0;      // the box's centre, left positive
  double width_m = 0.2;        // across (a 1:14 trailer)
  double depth_m = 0.5;        // along
  double wall_radius_m = 0.0;  // a round wall centred on the lidar; 0: none
  // Where the device's 0 direction points, counter-clockwise from forward (the trucks': 180).
  double mounting_yaw_deg = 180.0;
  double max_range_m = 25.0;
};

class BoxScene final : public ScanSource {
 public:
  explicit BoxScene(const BoxSceneConfig& config);
  Return At(std::uint64_t revolution, double device_angle_deg) const override;

 private:
  BoxSceneConfig config_;
  std::vector<sim::Segment2> segments_;
};

}  // namespace cyclops::drivers::rplidar::emulator
