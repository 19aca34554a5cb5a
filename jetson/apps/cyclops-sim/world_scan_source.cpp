#include "world_scan_source.hpp"

#include <cmath>
#include <numbers>

#include "hash_noise.hpp"

namespace cyclops::apps {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr std::uint8_t kReturnQuality = 47;
constexpr std::uint64_t kGrazingStream = 0x6752415aU;

}  // namespace

WorldScanSource::WorldScanSource(std::size_t truck, double mounting_yaw_deg, std::uint64_t seed)
    : truck_(truck), mounting_yaw_deg_(mounting_yaw_deg), seed_(seed) {}

void WorldScanSource::Update(const sim::World& world) {
  const sim::SimTruck& me = world.truck(truck_);
  lidar_ = me.spec().lidar;
  pose_ = me.LidarPose();
  segments_.clear();
  world.AppendSeenBy(truck_, segments_);
  seen_ = true;
}

drivers::rplidar::emulator::Return WorldScanSource::At(std::uint64_t revolution,
                                                       double device_angle_deg) const {
  if (!seen_) {
    return {};
  }
  // The device turns clockwise from its 0 direction, which points at the mounting yaw.
  const double heading_rad = pose_.heading_rad + (mounting_yaw_deg_ - device_angle_deg) * kDegToRad;
  double incidence_cos = 1.0;
  const double range_m =
      sim::LidarSimulator::Cast(pose_.position, heading_rad, segments_, &incidence_cos);
  if (!std::isfinite(range_m) || range_m < lidar_.min_range_m || range_m > lidar_.max_range_m) {
    return {};
  }
  // As the lock-step lidar: a beam near grazing comes back only sometimes, here by a hash of
  // the beam so that the same world gives the same scan.
  if (std::fabs(incidence_cos) < std::cos(lidar_.grazing_limit_deg * kDegToRad)) {
    const auto beam = static_cast<std::uint64_t>(std::llround(device_angle_deg * 64.0));
    const double draw = drivers::rplidar::emulator::Unit(
        drivers::rplidar::emulator::Hash(seed_, kGrazingStream, revolution * 23040U + beam));
    if (draw >= lidar_.grazing_return) {
      return {};
    }
  }
  return {range_m, kReturnQuality};
}

}  // namespace cyclops::apps
