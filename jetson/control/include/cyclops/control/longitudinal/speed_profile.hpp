#pragma once

// The leader's speed reference: the control centre's target speed, reached at bounded
// acceleration and deceleration (a step in the target must not become a step in the
// reference: the followers feed it forward).

#include "cyclops/common/param_spec.hpp"

namespace cyclops::control {

struct SpeedProfileParams {
  double max_accel_mps2 = 0.3;
  double max_decel_mps2 = 0.5;
  double max_speed_mps = 1.4;  // V_r^max
};

// Every key of the section `speed_profile`, its unit and range (docs/params.md lists them).
const ParamTable<SpeedProfileParams>& SpeedProfileParamTable();

class SpeedProfile {
 public:
  explicit SpeedProfile(SpeedProfileParams params = {}) : params_(params) {}

  // Moves the reference toward `target_mps` over dt and returns it.
  double Step(double target_mps, double dt_s);
  // Lowers the reference at once (an emergency or a stop that cannot wait for the ramp).
  void Hold(double reference_mps) { reference_mps_ = reference_mps; }
  double reference_mps() const { return reference_mps_; }
  const SpeedProfileParams& params() const { return params_; }

 private:
  SpeedProfileParams params_;
  double reference_mps_ = 0.0;
};

}  // namespace cyclops::control
