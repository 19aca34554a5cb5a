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

namespace {

// Exact discretisation of a first-order low-pass at `cutoff_hz` for an interval of `dt_s`.
double LowPassGain(double cutoff_hz, double dt_s) {
  return 1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_hz * dt_s);
}

}  // namespace

void GapController::OnGap(double gap_m, double gap_reference_m, double t_s, double speed_mps) {
  const double error = gap_reference_m - gap_m;
  if (error_m_ && t_s > last_t_s_) {
    const double dt = t_s - last_t_s_;
    // On the measurement only: a step in the reference (a new target, the wider sensor-only
    // gap) must not kick the speed. For the ramps the centre sends, the difference from
    // eq. (6) is K_GD times the ramp's rate (0.003 m/s for paper Scenario 2).
    const double raw_rate = -(gap_m - last_gap_m_) / dt;
    error_rate_mps_ += LowPassGain(params_.derivative_cutoff_hz, dt) * (raw_rate - error_rate_mps_);
    const double predecessor = std::max(0.0, speed_mps - error_rate_mps_);
    if (have_predecessor_) {
      const double raw_accel = (predecessor - predecessor_mps_) / dt;
      predecessor_accel_mps2_ +=
          LowPassGain(params_.accel_cutoff_hz, dt) * (raw_accel - predecessor_accel_mps2_);
    }
    predecessor_mps_ = predecessor;
    have_predecessor_ = true;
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
  return SaturateReference(v, max_reference_mps_);
}

double GapController::SensedPredecessorReference(double lag_s) const {
  // Only a clear deceleration counts: the lidar's noise, differentiated twice, is no reason to
  // move a follower that drives behind a steady predecessor.
  const double slowing = std::min(predecessor_accel_mps2_ + params_.accel_deadband_mps2, 0.0);
  return std::max(0.0, predecessor_mps_ + lag_s * slowing);
}

void GapController::Reset() {
  error_m_.reset();
  error_rate_mps_ = 0.0;
  have_predecessor_ = false;
  predecessor_mps_ = 0.0;
  predecessor_accel_mps2_ = 0.0;
}

}  // namespace cyclops::control

namespace cyclops::control {
namespace {

// V_r^max is a platoon limit, not a row.
const ParamSpec<GapControllerParams> kGapControllerParamsRows[] = {
    {"kp_per_s", [](GapControllerParams& p) -> double& { return p.kp_per_s; }, "1/s", 0.0, 10.0,
     "K_GP: reference speed per metre of gap error"},
    {"kd", [](GapControllerParams& p) -> double& { return p.kd; }, "", 0.0, 10.0,
     "K_GD: reference speed per gap-error rate"},
    {"derivative_cutoff_hz",
     [](GapControllerParams& p) -> double& { return p.derivative_cutoff_hz; }, "Hz", 0.0, 100.0,
     "the gap error rate's low-pass cutoff", 1.0, ParamBounds::kOpenMin},
    {"accel_cutoff_hz", [](GapControllerParams& p) -> double& { return p.accel_cutoff_hz; }, "Hz",
     0.0, 100.0, "the predecessor's acceleration's low-pass cutoff", 1.0, ParamBounds::kOpenMin},
    {"accel_deadband_mps2", [](GapControllerParams& p) -> double& { return p.accel_deadband_mps2; },
     "m/s^2", 0.0, 10.0, "a predecessor slowing by less is taken as steady"},
    {"time_gap_s", [](GapControllerParams& p) -> double& { return p.time_gap_s; }, "s", 0.0, 5.0,
     "h: the gap grows by h times the speed; 0 keeps it constant"},
};

const ParamTable<GapControllerParams> kGapControllerParamsTable{"gap_controller",
                                                                kGapControllerParamsRows};

}  // namespace

const ParamTable<GapControllerParams>& GapControllerParamTable() {
  return kGapControllerParamsTable;
}

}  // namespace cyclops::control
