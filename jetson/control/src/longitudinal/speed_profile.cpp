#include "cyclops/control/longitudinal/speed_profile.hpp"

#include <algorithm>

namespace cyclops::control {

double SpeedProfile::Step(double target_mps, double dt_s) {
  const double target = std::clamp(target_mps, 0.0, max_speed_mps_);
  const double up = params_.max_accel_mps2 * dt_s;
  const double down = params_.max_decel_mps2 * dt_s;
  reference_mps_ = std::clamp(target, reference_mps_ - down, reference_mps_ + up);
  return reference_mps_;
}

}  // namespace cyclops::control

namespace cyclops::control {
namespace {

// V_r^max is a platoon limit, not a row.
const ParamSpec<SpeedProfileParams> kSpeedProfileParamsRows[] = {
    {"max_accel_mps2", [](SpeedProfileParams& p) -> double& { return p.max_accel_mps2; }, "m/s^2",
     0.0, 10.0, "the leader's reference rises at most this fast", 1.0, ParamBounds::kOpenMin},
    {"max_decel_mps2", [](SpeedProfileParams& p) -> double& { return p.max_decel_mps2; }, "m/s^2",
     0.0, 10.0, "the leader's reference falls at most this fast", 1.0, ParamBounds::kOpenMin},
};

const ParamTable<SpeedProfileParams> kSpeedProfileParamsTable{"speed_profile",
                                                              kSpeedProfileParamsRows};

}  // namespace

const ParamTable<SpeedProfileParams>& SpeedProfileParamTable() {
  return kSpeedProfileParamsTable;
}

}  // namespace cyclops::control
