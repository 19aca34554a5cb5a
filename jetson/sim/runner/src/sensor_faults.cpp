#include "sensor_faults.hpp"

#include <cmath>

namespace cyclops::sim {

SensorFaults::SensorFaults(std::size_t trucks, std::uint64_t seed)
    : frozen_(trucks), noise_(seed ^ 0x5EED5u) {}

std::optional<cv::Mat> SensorFaults::Repeated(std::size_t i, const FaultState& faults) const {
  if (faults.camera_freeze[i] && !frozen_[i].empty()) {
    return frozen_[i];  // the driver hands out the last frame again
  }
  return std::nullopt;
}

cv::Mat SensorFaults::Degraded(std::size_t i, const FaultState& faults, const cv::Mat& frame) {
  cv::Mat out = frame;
  if (faults.camera_freeze[i] && frozen_[i].empty()) {
    frozen_[i] = out.clone();
  } else if (!faults.camera_freeze[i]) {
    frozen_[i].release();
  }
  if (faults.camera_black[i]) {
    out = cv::Mat::zeros(out.size(), CV_8UC1);
  }
  if (faults.camera_noise_dn[i] > 0.0) {
    cv::Mat noise(out.size(), CV_16SC1);
    noise_.fill(noise, cv::RNG::NORMAL, 0.0, faults.camera_noise_dn[i]);
    cv::Mat level;
    out.convertTo(level, CV_16SC1);
    level += noise;
    cv::Mat noisy;
    level.convertTo(noisy, CV_8UC1);  // saturates at 0 and 255
    out = noisy;
  }
  return out;
}

void SensorFaults::Degrade(std::size_t i, const FaultState& faults, LidarScan& scan) {
  if (faults.lidar_noise_m[i] > 0.0) {
    for (float& r : scan.ranges_m) {
      if (!std::isnan(r)) {
        r += static_cast<float>(noise_.gaussian(faults.lidar_noise_m[i]));
      }
    }
  }
}

}  // namespace cyclops::sim
