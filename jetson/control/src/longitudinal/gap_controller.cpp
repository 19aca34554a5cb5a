#include "cyclops/control/longitudinal/gap_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cyclops::control {

double SaturateReference(double reference_mps, double max_reference_mps) {
  return std::clamp(reference_mps, 0.0, max_reference_mps);
}

double GapController::GapReference(double commanded_gap_m, double speed_mps) const {
  return commanded_gap_m + params_.time_gap_s * std::max(speed_mps, 0.0);
}

void GapController::OnGap(double gap_m, double gap_reference_m, double t_s) {
  const double error = gap_reference_m - gap_m;
  if (error_m_ && t_s > last_t_s_) {
    const double dt = t_s - last_t_s_;
    // On the measurement only: a step in the reference (a new target, the wider sensor-only
    // gap) must not kick the speed. For the ramps the centre sends, the difference from
    // eq. (6) is K_GD times the ramp's rate (0.003 m/s for paper Scenario 2).
    const double raw_rate = -(gap_m - last_gap_m_) / dt;
    // Exact discretisation of a first-order low-pass for this interval.
    const double alpha =
        1.0 - std::exp(-2.0 * std::numbers::pi * params_.derivative_cutoff_hz * dt);
    error_rate_mps_ += alpha * (raw_rate - error_rate_mps_);
  }
  error_m_ = error;
  last_gap_m_ = gap_m;
  last_t_s_ = t_s;
}

double GapController::Reference(double predecessor_reference_mps) const {
  if (!error_m_) {
    return 0.0;
  }
  const double v =
      predecessor_reference_mps - params_.kp_per_s * *error_m_ - params_.kd * error_rate_mps_;
  return SaturateReference(v, params_.max_reference_mps);
}

void GapController::Reset() {
  error_m_.reset();
  error_rate_mps_ = 0.0;
}

}  // namespace cyclops::control
