#pragma once

// What a served truck's emulated RPLidar sees: the simulated world as it is at the moment each
// beam fires (the emulator asks for a beam when it is due in real time), ray-cast from the
// truck's lidar with the lock-step lidar's range limits and grazing dropouts. The emulator adds
// the range noise.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "cyclops/common/geometry.hpp"
#include "cyclops/sim/lidar.hpp"
#include "cyclops/sim/world.hpp"
#include "scan_source.hpp"

namespace cyclops::apps {

class WorldScanSource final : public drivers::rplidar::emulator::ScanSource {
 public:
  // `mounting_yaw_deg`: where the device's 0 direction points in the tractor frame (the truck's
  // `lidar.mounting_yaw_deg`; 180 on the original trucks).
  WorldScanSource(std::size_t truck, double mounting_yaw_deg, std::uint64_t seed);

  // The world after a step.
  void Update(const sim::World& world);

  drivers::rplidar::emulator::Return At(std::uint64_t revolution,
                                        double device_angle_deg) const override;

 private:
  std::size_t truck_;
  double mounting_yaw_deg_;
  std::uint64_t seed_;
  sim::LidarConfig lidar_;
  Pose2 pose_;
  std::vector<sim::Segment2> segments_;
  bool seen_ = false;  // no world yet: nothing returns
};

}  // namespace cyclops::apps
