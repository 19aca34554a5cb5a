#include "cyclops/control/longitudinal/emergency_braking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cyclops::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

double EmergencyBraking::StopDistance(double speed_mps, double decel_mps2, double latency_s,
                                      double standoff_m) {
  if (decel_mps2 <= 0.0) {
    return kInf;
  }
  const double v = std::max(speed_mps, 0.0);
  return v * latency_s + v * v / (2.0 * decel_mps2) + standoff_m;
}

double EmergencyBraking::StoppableSpeed(double distance_m, double decel_mps2, double latency_s,
                                        double standoff_m) {
  const double room_m = distance_m - standoff_m;
  if (room_m <= 0.0 || decel_mps2 <= 0.0) {
    return 0.0;
  }
  const double t = std::max(latency_s, 0.0);
  return 2.0 * room_m / (t + std::sqrt(t * t + 2.0 * room_m / decel_mps2));
}

BrakingDecision EmergencyBraking::Assess(std::optional<double> obstacle_distance_m,
                                         double speed_mps) {
  const EmergencyBrakingParams& p = params_;
  const double v = std::max(speed_mps, 0.0);
  const double comfort_stop_m = p.standoff_m + p.stop_margin_m;
  BrakingDecision out;
  out.stop_distance_m = StopDistance(v, p.brake_decel_mps2, p.latency_s, p.standoff_m);
  out.slow_down_distance_m = StopDistance(v, p.comfort_decel_mps2, p.latency_s, comfort_stop_m);

  if (braking_ && v <= p.standstill_mps &&
      (!obstacle_distance_m || *obstacle_distance_m >= release_distance_m_)) {
    braking_ = false;
  }
  if (!braking_ && obstacle_distance_m) {
    const double d = *obstacle_distance_m;
    const double trigger_decel_mps2 =
        std::max((1.0 - p.brake_margin) * p.brake_decel_mps2, p.comfort_decel_mps2);
    if (d <= p.standoff_m || v > StoppableSpeed(d, trigger_decel_mps2, p.latency_s, p.standoff_m)) {
      braking_ = true;
      release_distance_m_ = out.slow_down_distance_m;
    }
  }

  out.brake = braking_;
  if (braking_) {
    out.speed_limit_mps = 0.0;
    return out;
  }
  out.speed_limit_mps = kInf;
  if (obstacle_distance_m) {
    const double zone_m = StopDistance(std::max(v, zone_speed_mps_), p.comfort_decel_mps2,
                                       p.latency_s, comfort_stop_m);
    if (*obstacle_distance_m < zone_m) {
      out.speed_limit_mps =
          StoppableSpeed(*obstacle_distance_m, p.comfort_decel_mps2, p.latency_s, comfort_stop_m);
    }
  }
  return out;
}

}  // namespace cyclops::control
