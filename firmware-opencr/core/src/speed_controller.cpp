#include "cyclops/fw/speed_controller.hpp"

#include <algorithm>

namespace cyclops::fw {

const SpeedLoopTerms& SpeedController::Step(float reference_mps, float measured_mps, float dt_s) {
  const float error = reference_mps - measured_mps;
  integral_mps_ += gains_.ki_per_s * error * dt_s;
  terms_.ff_mps = gains_.kf * reference_mps;
  terms_.p_mps = gains_.kp * error;
  terms_.i_mps = integral_mps_;
  terms_.aw_mps = anti_windup_mps_;
  terms_.unsaturated_mps = terms_.ff_mps + terms_.p_mps + terms_.i_mps + terms_.aw_mps;
  terms_.command_mps = std::clamp(terms_.unsaturated_mps, 0.0f, gains_.max_mps);
  // The back-calculation sum runs to k-1: this step's excess acts from the next step on.
  anti_windup_mps_ += gains_.ka * (terms_.command_mps - terms_.unsaturated_mps);
  return terms_;
}

void SpeedController::Reset() {
  integral_mps_ = 0.0f;
  anti_windup_mps_ = 0.0f;
  terms_ = SpeedLoopTerms{};
}

}  // namespace cyclops::fw
