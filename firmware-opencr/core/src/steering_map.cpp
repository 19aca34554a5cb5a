#include "cyclops/fw/steering_map.hpp"

#include <algorithm>
#include <cmath>

namespace cyclops::fw {

SteeringMap::SteeringMap(float center_us, float scale_us_per_rad, float min_us, float max_us,
                         float slew_rad_per_s)
    : pulse_us_(static_cast<std::uint16_t>(std::lround(center_us))) {
  Configure(center_us, scale_us_per_rad, min_us, max_us, slew_rad_per_s);
}

void SteeringMap::Configure(float center_us, float scale_us_per_rad, float min_us, float max_us,
                            float slew_rad_per_s) {
  center_us_ = center_us;
  scale_us_per_rad_ = scale_us_per_rad;
  min_us_ = min_us;
  max_us_ = max_us;
  slew_rad_per_s_ = slew_rad_per_s;
  const float to_min = (min_us - center_us) / scale_us_per_rad;
  const float to_max = (max_us - center_us) / scale_us_per_rad;
  min_angle_rad_ = std::min(to_min, to_max);
  max_angle_rad_ = std::max(to_min, to_max);
}

std::uint16_t SteeringMap::Step(float target_rad, float dt_s) {
  const float target = std::clamp(target_rad, min_angle_rad_, max_angle_rad_);
  const float max_step = slew_rad_per_s_ * dt_s;
  angle_rad_ += std::clamp(target - angle_rad_, -max_step, max_step);
  const float pulse = std::clamp(center_us_ + scale_us_per_rad_ * angle_rad_, min_us_, max_us_);
  pulse_us_ = static_cast<std::uint16_t>(std::lround(pulse));
  return pulse_us_;
}

}  // namespace cyclops::fw
