#pragma once

#include <cstdint>

#include "cyclops/fw/hal/wheel_encoder.hpp"

namespace cyclops::fw {

// Wheel speed from timestamped encoder edges. Each tick with new edges measures the distance of
// those edges over the time between the newest edge now and the newest edge of the last tick that
// had any: resolution comes from the edge timer, not from the count per tick. Between edges the
// estimate can only fall (one count per elapsed time bounds it), and it is zero after the
// zero-speed timeout. A first-order low-pass with cutoff `filter_hz` smooths the result.
class EncoderSpeed {
 public:
  EncoderSpeed(float counts_per_rev, float wheel_diameter_m, float filter_hz,
               float zero_speed_timeout_s);

  // New geometry or filter; the count and edge history carry over.
  void Configure(float counts_per_rev, float wheel_diameter_m, float filter_hz,
                 float zero_speed_timeout_s);

  float Update(const hal::EncoderReading& reading, std::uint64_t now_us, float dt_s);

  float speed_mps() const { return filtered_mps_; }
  std::int32_t count() const { return last_count_; }
  float metres_per_count() const { return metres_per_count_; }

 private:
  float metres_per_count_ = 0.0f;
  float filter_hz_ = 0.0f;
  std::uint64_t zero_speed_timeout_us_ = 0;
  std::int32_t last_count_ = 0;
  std::uint64_t last_edge_us_ = 0;
  bool have_edge_ = false;
  float raw_mps_ = 0.0f;
  float filtered_mps_ = 0.0f;
};

}  // namespace cyclops::fw
