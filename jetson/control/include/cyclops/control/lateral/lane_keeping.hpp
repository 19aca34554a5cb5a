#pragma once

// Lane keeping, paper eq. (9)-(10):
//
//   δ = -K(v)·e - K_L(v)·e_L,   e = e_L - L·tan θ
//
// e_L: the truck's lateral offset from the lane's centre path at the preview point (left
// positive); θ: the truck's heading relative to the path there (left positive); L: the
// distance over which e_L is carried back to estimate the offset near the truck, which the
// camera cannot see. Gains are scheduled on the measured speed; the output is limited in angle
// and in rate. SI throughout: metres, radians, rad/m for the gains.

#include <cstdint>

#include "cyclops/common/param_spec.hpp"
#include "cyclops/control/lateral/gain_schedule.hpp"

namespace cyclops::control {

struct LaneKeepingParams {
  GainSchedule k_rad_per_m = GainSchedule::Constant(2.18);   // K(v), on e
  GainSchedule kl_rad_per_m = GainSchedule::Constant(2.18);  // K_L(v), on e_L
  double lookback_m = 1.24;                                  // L
  double max_steer_rad = 0.40;
  double max_steer_rate_rad_per_s = 5.0;

  // The original trucks' gains (shared/reference/original-implementation.md 4.3): K below
  // 0.65 m/s, then its quartics in speed, evaluated every 0.05 m/s up to its 1.2 m/s cap and
  // converted from deg/px at 831 px/m. Truck 0 is the LV; unknown ids get FV1's.
  static LaneKeepingParams OriginalTruck(std::uint32_t truck_id);
};

// Every key of the section `lane_keeping`, its unit and range (docs/params.md lists them).
const ParamTable<LaneKeepingParams>& LaneKeepingParamTable();

struct LaneKeepingOutput {
  double steer_rad = 0.0;
  double lateral_error_m = 0.0;  // e, the estimate near the truck
};

class LaneKeeping {
 public:
  explicit LaneKeeping(LaneKeepingParams params = {}) : params_(std::move(params)) {}

  LaneKeepingOutput Update(double preview_error_m, double heading_error_rad, double speed_mps,
                           double dt_s);
  // Starts the rate limit from `steer_rad` (the angle in force when lane keeping takes over).
  void Reset(double steer_rad = 0.0) { steer_rad_ = steer_rad; }
  double steer_rad() const { return steer_rad_; }
  const LaneKeepingParams& params() const { return params_; }

 private:
  LaneKeepingParams params_;
  double steer_rad_ = 0.0;
};

}  // namespace cyclops::control
