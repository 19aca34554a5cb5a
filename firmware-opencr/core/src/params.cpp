#include "cyclops/fw/params.hpp"

#include <array>
#include <cmath>

namespace cyclops::fw {
namespace {

struct MotorMap3 {
  float a, b, c;
};

// Paper Table II: f_i(p) = a_i p^2 + b_i p + c_i for LV (0), FV1 (1), FV2 (2).
constexpr std::array<MotorMap3, 3> kTableII = {{
    {-1.1446e-5f, 0.048278f, -47.94f},
    {-2.0975e-5f, 0.08152f, -76.87f},
    {-1.0444e-5f, 0.043253f, -42.3682f},
}};

#define CYCLOPS_PARAM(id, field, min, max, disarmed_only, integer)                    \
  ParamSpec {                                                                         \
    &Params::field, cyclops_link_ParamId_PARAM_##id, min, max, disarmed_only, integer \
  }

// A plain array: GCC 12 places a deduced constexpr std::array in .data (RAM) rather than flash.
constexpr ParamSpec kSpecs[] = {
    CYCLOPS_PARAM(SPEED_KF, speed_kf, 0.0f, 5.0f, false, false),
    CYCLOPS_PARAM(SPEED_KP, speed_kp, 0.0f, 10.0f, false, false),
    CYCLOPS_PARAM(SPEED_KI_PER_S, speed_ki_per_s, 0.0f, 50.0f, false, false),
    CYCLOPS_PARAM(SPEED_KA, speed_ka, 0.0f, 10.0f, false, false),
    CYCLOPS_PARAM(SPEED_MAX_MPS, speed_max_mps, 0.1f, 3.0f, false, false),
    CYCLOPS_PARAM(MOTOR_A_MPS_PER_US2, motor_a_mps_per_us2, -1e-3f, 0.0f, true, false),
    CYCLOPS_PARAM(MOTOR_B_MPS_PER_US, motor_b_mps_per_us, 0.0f, 1.0f, true, false),
    CYCLOPS_PARAM(MOTOR_C_MPS, motor_c_mps, -500.0f, 500.0f, true, false),
    CYCLOPS_PARAM(ESC_NEUTRAL_US, esc_neutral_us, 1000.0f, 2000.0f, true, true),
    CYCLOPS_PARAM(ESC_MAX_US, esc_max_us, 1000.0f, 2200.0f, true, true),
    CYCLOPS_PARAM(SERVO_CENTER_US, servo_center_us, 800.0f, 2200.0f, true, true),
    CYCLOPS_PARAM(SERVO_SCALE_US_PER_RAD, servo_scale_us_per_rad, -5000.0f, 5000.0f, true, false),
    CYCLOPS_PARAM(SERVO_MIN_US, servo_min_us, 800.0f, 2200.0f, true, true),
    CYCLOPS_PARAM(SERVO_MAX_US, servo_max_us, 800.0f, 2200.0f, true, true),
    CYCLOPS_PARAM(SERVO_SLEW_RAD_PER_S, servo_slew_rad_per_s, 0.1f, 100.0f, false, false),
    CYCLOPS_PARAM(COMMAND_TIMEOUT_MS, command_timeout_ms, 20.0f, 1000.0f, true, true),
    CYCLOPS_PARAM(DISARM_TIMEOUT_MS, disarm_timeout_ms, 50.0f, 10000.0f, true, true),
    CYCLOPS_PARAM(FAILSAFE_DECEL_MPS2, failsafe_decel_mps2, 0.1f, 20.0f, false, false),
    CYCLOPS_PARAM(LOOP_PERIOD_MS, loop_period_ms, 1.0f, 100.0f, true, true),
    CYCLOPS_PARAM(TELEMETRY_PERIOD_MS, telemetry_period_ms, 5.0f, 1000.0f, false, true),
    CYCLOPS_PARAM(ENCODER_COUNTS_PER_REV, encoder_counts_per_rev, 1.0f, 10000.0f, true, true),
    CYCLOPS_PARAM(WHEEL_DIAMETER_M, wheel_diameter_m, 0.01f, 1.0f, true, false),
    CYCLOPS_PARAM(SPEED_FILTER_HZ, speed_filter_hz, 0.5f, 200.0f, false, false),
    CYCLOPS_PARAM(ZERO_SPEED_TIMEOUT_MS, zero_speed_timeout_ms, 10.0f, 2000.0f, false, true),
    CYCLOPS_PARAM(TRUCK_ID, truck_id, 0.0f, 15.0f, true, true),
    CYCLOPS_PARAM(ESC_BRAKE_US, esc_brake_us, 0.0f, 2000.0f, true, true),
    CYCLOPS_PARAM(ESTOP_BRAKE_MS, estop_brake_ms, 0.0f, 5000.0f, true, true),
    CYCLOPS_PARAM(STANDSTILL_MPS, standstill_mps, 0.005f, 0.5f, false, false),
};

#undef CYCLOPS_PARAM

constexpr std::size_t kSpecCount = sizeof kSpecs / sizeof kSpecs[0];

constexpr bool SpecsCoverEveryIdInOrder() {
  for (std::size_t i = 0; i < kSpecCount; ++i) {
    if (static_cast<std::size_t>(kSpecs[i].id) != i + 1) {
      return false;
    }
  }
  return static_cast<std::size_t>(_cyclops_link_ParamId_MAX) == kSpecCount;
}
static_assert(SpecsCoverEveryIdInOrder(), "kSpecs must list every ParamId once, in id order");

}  // namespace

Params Params::ForTruck(std::uint32_t truck_id) {
  Params p;
  const MotorMap3& map = kTableII[truck_id < kTableII.size() ? truck_id : 0];
  p.motor_a_mps_per_us2 = map.a;
  p.motor_b_mps_per_us = map.b;
  p.motor_c_mps = map.c;
  p.truck_id = static_cast<float>(truck_id);
  return p;
}

std::span<const ParamSpec> ParamSpecs() {
  return kSpecs;
}

const ParamSpec* FindParamSpec(cyclops_link_ParamId id) {
  const auto index = static_cast<std::size_t>(id);
  if (index == 0 || index > kSpecCount) {
    return nullptr;
  }
  return &kSpecs[index - 1];
}

bool ParamsConsistent(const Params& p) {
  // The map must rise through the ESC's forward range: its vertex (the top speed) lies above
  // neutral, so that the inverse's lower branch covers (0, top speed].
  const float a = p.motor_a_mps_per_us2;
  const float b = p.motor_b_mps_per_us;
  const bool motor_rises = b > 0.0f && (a == 0.0f || -b / (2.0f * a) > p.esc_neutral_us);
  return motor_rises && p.esc_neutral_us < p.esc_max_us && p.servo_min_us < p.servo_center_us &&
         p.servo_center_us < p.servo_max_us && p.servo_scale_us_per_rad != 0.0f &&
         p.command_timeout_ms < p.disarm_timeout_ms;
}

cyclops_link_ParamStatus SetParam(Params& params, cyclops_link_ParamId id, float value,
                                  bool outputs_live) {
  const ParamSpec* spec = FindParamSpec(id);
  if (spec == nullptr) {
    return cyclops_link_ParamStatus_PARAM_STATUS_UNKNOWN_ID;
  }
  if (!std::isfinite(value)) {
    return cyclops_link_ParamStatus_PARAM_STATUS_NOT_FINITE;
  }
  if (spec->integer) {
    value = std::nearbyint(value);
  }
  if (value < spec->min || value > spec->max) {
    return cyclops_link_ParamStatus_PARAM_STATUS_OUT_OF_RANGE;
  }
  if (spec->disarmed_only && outputs_live) {
    return cyclops_link_ParamStatus_PARAM_STATUS_BUSY;
  }
  Params candidate = params;
  candidate.*(spec->field) = value;
  if (!ParamsConsistent(candidate)) {
    return cyclops_link_ParamStatus_PARAM_STATUS_INCONSISTENT;
  }
  params = candidate;
  return cyclops_link_ParamStatus_PARAM_STATUS_OK;
}

std::optional<float> GetParam(const Params& params, cyclops_link_ParamId id) {
  const ParamSpec* spec = FindParamSpec(id);
  if (spec == nullptr) {
    return std::nullopt;
  }
  return params.*(spec->field);
}

}  // namespace cyclops::fw
