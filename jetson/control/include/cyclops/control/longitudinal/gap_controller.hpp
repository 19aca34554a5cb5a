#pragma once

// The followers' gap control, paper eq. (6)-(8): the predecessor's saturated speed reference
// (from V2V) as feed-forward, plus PD on the gap error, saturated to [0, V_r^max]:
//
//   v_r,i = v̄_r,i-1 - K_GP·d̃ - K_GD·(d̃(k) - d̃(k-1))/T_s,   d̃ = d_r - d,   v̄_r,i = sat(v_r,i)
//
// Gap measurements arrive at the lidar's rate, so the derivative uses the time between them
// and a first-order low-pass (a raw difference of 10 Hz lidar gaps is mostly noise), and it
// acts on the measured gap alone, so that a step in the reference does not kick. The
// spacing policy is the paper's constant gap by default, or a constant time gap
// d_r = d_0 + h·v when `time_gap_s` > 0.

#include <optional>

#include "cyclops/common/param_spec.hpp"
#include "cyclops/interfaces/truck_geometry.hpp"

namespace cyclops::control {

struct GapControllerParams {
  double kp_per_s = 0.5;  // K_GP: (m/s) of reference per metre of gap error
  double kd = 0.1;        // K_GD: (m/s) per (m/s) of gap-error rate
  double derivative_cutoff_hz = 2.0;
  double accel_cutoff_hz = 1.0;  // the predecessor's acceleration, from the lidar
  // A predecessor slowing by less than this is taken as steady (SensedPredecessorReference); a
  // coasting one slows by its speed over 0.8 s, 1.9 m/s^2 at 1.5 m/s.
  double accel_deadband_mps2 = 0.3;
  double time_gap_s = 0.0;  // h; 0 keeps the commanded gap constant
};

// Every key of the section `gap_controller`, its unit and range (docs/params.md lists them).
const ParamTable<GapControllerParams>& GapControllerParamTable();

class GapController {
 public:
  explicit GapController(GapControllerParams params = {}, PlatoonLimits limits = {})
      : params_(params), max_reference_mps_(limits.max_reference_mps) {}

  // The gap reference for a commanded gap and the truck's speed (the spacing policy).
  double GapReference(double commanded_gap_m, double speed_mps) const;

  // A new gap measurement at time t, with this truck's speed then; the derivative runs over
  // the time since the last one.
  void OnGap(double gap_m, double gap_reference_m, double t_s, double speed_mps);
  // The saturated reference v̄_r,i for the predecessor's v̄_r,i-1; 0 before the first gap.
  double Reference(double predecessor_reference_mps) const;

  // Forgets the error history (after the target was lost, or on a stop).
  void Reset();

  std::optional<double> gap_error_m() const { return error_m_; }
  double gap_error_rate_mps() const { return error_rate_mps_; }
  // What the lidar says of the predecessor: its speed (this truck's less the closing rate) and
  // its acceleration (that speed's filtered derivative); 0 before two gaps.
  double predecessor_speed_mps() const { return predecessor_mps_; }
  double predecessor_accel_mps2() const { return predecessor_accel_mps2_; }
  // The reference the predecessor drives on, as the lidar shows it: a truck whose speed follows
  // its reference with the time constant `lag_s` is slowing at (v - v_r)/lag, so its
  // reference is v + lag·a while it slows (a beyond a deadband). Without V2V this is the
  // feed-forward that slows a
  // follower as soon as its predecessor does: its speed alone lags a coasting predecessor by
  // the follower's own lag.
  double SensedPredecessorReference(double lag_s) const;
  const GapControllerParams& params() const { return params_; }

 private:
  GapControllerParams params_;
  double max_reference_mps_;       // V_r^max
  std::optional<double> error_m_;  // d̃ = d_r - d
  double last_gap_m_ = 0.0;
  double last_t_s_ = 0.0;
  double error_rate_mps_ = 0.0;
  bool have_predecessor_ = false;
  double predecessor_mps_ = 0.0;
  double predecessor_accel_mps2_ = 0.0;
};

// sat_r of eq. (8).
double SaturateReference(double reference_mps, double max_reference_mps);

}  // namespace cyclops::control
