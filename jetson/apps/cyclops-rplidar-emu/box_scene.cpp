#include "box_scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cyclops::drivers::rplidar::emulator {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr std::uint8_t kReturnQuality = 47;

}  // namespace

BoxScene::BoxScene(const BoxSceneConfig& config) : config_(config) {
  const double x0 = config.distance_m;
  const double x1 = config.distance_m + config.depth_m;
  const double y0 = config.lateral_m - config.width_m / 2.0;
  const double y1 = config.lateral_m + config.width_m / 2.0;
  const Vec2 corners[] = {{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}};
  for (int i = 0; i < 4; ++i) {
    segments_.push_back({corners[i], corners[(i + 1) % 4]});
  }
}

Return BoxScene::At(std::uint64_t /*revolution*/, double device_angle_deg) const {
  // The device turns clockwise from its 0 direction, which points at the mounting yaw.
  const double heading_rad = (config_.mounting_yaw_deg - device_angle_deg) * kDegToRad;
  double range_m = sim::LidarSimulator::Cast({0.0, 0.0}, heading_rad, segments_);
  // The wall is a circle around the lidar: every beam meets it at its radius.
  if (config_.wall_radius_m > 0.0) {
    range_m = std::min(range_m, config_.wall_radius_m);
  }
  if (!std::isfinite(range_m) || range_m > config_.max_range_m) {
    return {};
  }
  return {range_m, kReturnQuality};
}

}  // namespace cyclops::drivers::rplidar::emulator
