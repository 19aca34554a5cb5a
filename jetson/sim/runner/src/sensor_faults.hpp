#pragma once

// What the sensor faults do to what a truck's perception sees: a frozen camera hands out its
// last frame again, a black one zeros, a noisy one adds Gaussian noise; a noisy lidar adds
// Gaussian noise to every return. One generator for every truck's noise, so that a run is
// deterministic for its seed.

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "cyclops/sim/fault_schedule.hpp"
#include "cyclops/sim/lidar.hpp"

namespace cyclops::sim {

class SensorFaults {
 public:
  SensorFaults(std::size_t trucks, std::uint64_t seed);

  // The frame truck `i`'s frozen camera repeats, if it is frozen and has taken one since: then
  // the camera takes none.
  std::optional<cv::Mat> Repeated(std::size_t i, const FaultState& faults) const;
  // What the truck's perception gets of `frame` (the one it took, or the one repeated). The
  // result shares the pixels of `frame` unless a fault changes them.
  cv::Mat Degraded(std::size_t i, const FaultState& faults, const cv::Mat& frame);

  void Degrade(std::size_t i, const FaultState& faults, LidarScan& scan);

 private:
  std::vector<cv::Mat> frozen_;
  cv::RNG noise_;
};

}  // namespace cyclops::sim
