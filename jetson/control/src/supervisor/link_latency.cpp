#include "cyclops/control/supervisor/link_latency.hpp"

#include <algorithm>

namespace cyclops::control {

void LinkLatency::OnSample(double age_s) {
  age_s = std::max(age_s, 0.0);
  age_s_ = started_ ? age_s_ + params_.smoothing * (age_s - age_s_) : age_s;
  started_ = true;
  if (age_s_ > params_.late_above_s) {
    late_ = true;
  } else if (age_s_ < params_.clear_below_s) {
    late_ = false;
  }
  if (age_s_ > params_.stale_above_s) {
    stale_ = true;
  } else if (age_s_ < params_.late_above_s) {
    stale_ = false;
  }
}

}  // namespace cyclops::control
