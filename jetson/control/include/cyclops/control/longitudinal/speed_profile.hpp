#pragma once

// The leader's speed reference: the control centre's target speed, reached at bounded
// acceleration and deceleration (a step in the target must not become a step in the
// reference: the followers feed it forward), up to V_r^max.

#include "cyclops/common/param_spec.hpp"
#include "cyclops/interfaces/truck_geometry.hpp"

namespace cyclops::control {

struct SpeedProfileParams {
  double max_accel_mps2 = 0.3;
  double max_decel_mps2 = 0.5;
};

// Every key of the section `speed_profile`, its unit and range (docs/params.md lists them).
const ParamTable<SpeedProfileParams>& SpeedProfileParamTable();

class SpeedProfile {
 public:
  explicit SpeedProfile(SpeedProfileParams params = {}, PlatoonLimits limits = {})
      : params_(params), max_speed_mps_(limits.max_reference_mps) {}

  // Moves the reference toward `target_mps` over dt and returns it.
  double Step(double target_mps, double dt_s);
  // Lowers the reference at once (an emergency or a stop that cannot wait for the ramp).
  void Hold(double reference_mps) { reference_mps_ = reference_mps; }
  double reference_mps() const { return reference_mps_; }
  const SpeedProfileParams& params() const { return params_; }

 private:
  SpeedProfileParams params_;
  double max_speed_mps_;
  double reference_mps_ = 0.0;
};

}  // namespace cyclops::control
