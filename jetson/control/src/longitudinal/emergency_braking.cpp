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

namespace cyclops::control {
namespace {

std::optional<ParamError> EmergencyBrakingParamsRelations(const EmergencyBrakingParams& p) {
  if (p.comfort_decel_mps2 > p.brake_decel_mps2) {
    return ParamError{"comfort_decel_mps2", "must not exceed brake_decel_mps2"};
  }
  return std::nullopt;
}

// V_r^max is a platoon limit, not a row.
const ParamSpec<EmergencyBrakingParams> kEmergencyBrakingParamsRows[] = {
    {"brake_decel_mps2", [](EmergencyBrakingParams& p) -> double& { return p.brake_decel_mps2; },
     "m/s^2", 0.0, 20.0, "what the truck can do at full braking", 1.0, ParamBounds::kOpenMin},
    {"comfort_decel_mps2",
     [](EmergencyBrakingParams& p) -> double& { return p.comfort_decel_mps2; }, "m/s^2", 0.0, 20.0,
     "the slow-down limit's deceleration", 1.0, ParamBounds::kOpenMin},
    {"latency_s", [](EmergencyBrakingParams& p) -> double& { return p.latency_s; }, "s", 0.0, 5.0,
     "sensing and actuation dead time"},
    {"standoff_m", [](EmergencyBrakingParams& p) -> double& { return p.standoff_m; }, "m", 0.0,
     10.0, "stop this far from the obstacle"},
    {"stop_margin_m", [](EmergencyBrakingParams& p) -> double& { return p.stop_margin_m; }, "m",
     0.0, 10.0, "an ordinary stop aims this far beyond the standoff"},
    {"brake_margin", [](EmergencyBrakingParams& p) -> double& { return p.brake_margin; }, "", 0.0,
     1.0, "the emergency test allows (1 - this) of brake_decel_mps2", 1.0, ParamBounds::kOpenMax},
    {"standstill_mps", [](EmergencyBrakingParams& p) -> double& { return p.standstill_mps; }, "m/s",
     0.0, 1.0, "a latched brake lets go only below this speed"},
};

const ParamTable<EmergencyBrakingParams> kEmergencyBrakingParamsTable{
    "emergency_braking", kEmergencyBrakingParamsRows, EmergencyBrakingParamsRelations};

}  // namespace

const ParamTable<EmergencyBrakingParams>& EmergencyBrakingParamTable() {
  return kEmergencyBrakingParamsTable;
}

}  // namespace cyclops::control
