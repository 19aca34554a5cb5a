#pragma once

// The leader's emergency braking on an obstacle its lidar sees in its path (the LV has no
// predecessor to keep a gap to, so nothing else stops it short of one).
//
// Distances are from the lidar to the obstacle. A truck at speed v keeps going for the dead
// time t (sensing + actuation) and then decelerates at a, so it needs
//
//   D(v, a) = v·t + v²/(2a) + d0                       (d0: the standoff to keep)
//
// and, inverting, the fastest it may go and still stop d0 short of an obstacle at distance d is
//
//   V(d, a) = a·(-t + sqrt(t² + 2(d - d0)/a)) = 2(d - d0) / (t + sqrt(t² + 2(d - d0)/a)),
//
// 0 when d <= d0 (the second form does not cancel for small a or short distances).
//
// Each cycle gives a speed limit and an emergency flag:
//  * slow down: the limit is V(d, comfort) toward a point stop_margin_m beyond the standoff,
//    so a reference that follows it brakes at about the comfort deceleration. The margin is
//    there because the speed loop lags the limit: the comfort and braking curves meet at
//    (d0, 0), where the dead-time term dominates both, and an ordinary stop aimed at the
//    standoff itself would end in the emergency every time. Inside the comfort stopping
//    distance of the truck's top speed the limit applies; it starts at or above any reference
//    the truck can be given there, so it never makes the reference jump; beyond that zone
//    (and with no obstacle) the limit is +inf.
//  * brake: the emergency, when the truck is already too fast to stop at the standoff even
//    with nearly all of its braking, (1 - brake_margin)·brake_decel_mps2, or the obstacle is
//    inside the standoff. A fraction of the deceleration rather than a speed or distance
//    margin, as those would close the gap to the slow-down curve near standstill again.
//
// Hysteresis: once set, `brake` stays (and the limit is 0) until the truck is at standstill
// and the obstacle is gone or beyond the slow-down distance of the speed the brake fired at.
// So the brake neither chatters on a noisy distance nor lets go while the obstacle that
// caused it is still close; after the release the slow-down limit applies again. A missing
// obstacle (nullopt: nothing in the path) removes the limit but not a latched brake before
// standstill. The caller is expected to hold an obstacle over a dropped scan (the tracker's
// age): one missing scan lifts the limit.

#include <algorithm>
#include <optional>

#include "cyclops/common/param_spec.hpp"
#include "cyclops/interfaces/truck_geometry.hpp"

namespace cyclops::control {

struct EmergencyBrakingParams {
  double brake_decel_mps2 = 1.0;    // what the truck can do at full braking
  double comfort_decel_mps2 = 0.4;  // the slow-down limit's deceleration
  double latency_s = 0.2;           // sensing + actuation dead time
  double standoff_m = 0.25;         // stop this far from the obstacle
  double stop_margin_m = 0.10;      // an ordinary stop aims this far beyond the standoff
  // The emergency test allows (1 - brake_margin)·brake_decel_mps2 (never less than the comfort
  // deceleration), so the brake fires before the last moment.
  double brake_margin = 0.2;
  double standstill_mps = 0.02;  // a latched brake lets go only below this speed
};

// Every key of the section `emergency_braking`, its unit and range (docs/params.md lists them).
const ParamTable<EmergencyBrakingParams>& EmergencyBrakingParamTable();

struct BrakingDecision {
  double speed_limit_mps = 0.0;  // +inf when there is no limit; 0 while braking
  bool brake = false;            // the emergency: brake at full deceleration now
  double stop_distance_m = 0.0;  // D(v, brake_decel) at the current speed
  // Where the limit falls below the current speed: D(v, comfort_decel) + stop_margin_m.
  double slow_down_distance_m = 0.0;
};

class EmergencyBraking {
 public:
  // The slow-down zone is sized for the fastest the truck drives: the platform's envelope, or
  // V_r^max where that is higher.
  explicit EmergencyBraking(EmergencyBrakingParams params = {}, PlatoonLimits limits = {})
      : params_(params),
        zone_speed_mps_(std::max(limits.envelope_speed_mps, limits.max_reference_mps)) {}

  // One cycle: the distance to the nearest obstacle in the path (nullopt: none) and the
  // truck's measured speed.
  BrakingDecision Assess(std::optional<double> obstacle_distance_m, double speed_mps);

  // Drops a latched brake (an explicit clear, e.g. from the control centre).
  void Reset() { braking_ = false; }
  bool braking() const { return braking_; }
  const EmergencyBrakingParams& params() const { return params_; }

  // D(v, a) above; +inf for a <= 0 (a truck that does not brake never stops).
  static double StopDistance(double speed_mps, double decel_mps2, double latency_s,
                             double standoff_m);
  // V(d, a) above; 0 inside the standoff or for a <= 0.
  static double StoppableSpeed(double distance_m, double decel_mps2, double latency_s,
                               double standoff_m);

 private:
  EmergencyBrakingParams params_;
  double zone_speed_mps_;
  bool braking_ = false;
  double release_distance_m_ = 0.0;
};

}  // namespace cyclops::control
