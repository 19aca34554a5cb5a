#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "link.pb.h"

namespace cyclops::fw {

// Every tunable of the firmware, in the units its name says. Defaults: paper (Lee et al., 2022)
// and the original trucks (shared/reference/original-implementation.md §4.1).
struct Params {
  float speed_kf = 1.0f;
  float speed_kp = 0.8f;
  float speed_ki_per_s = 2.0f;
  float speed_ka = 0.0001f;
  float speed_max_mps = 2.0f;
  // Motor map f(p) = a p^2 + b p + c, speed (m/s) at ESC pulse p (us); paper Table II.
  float motor_a_mps_per_us2 = -1.1446e-5f;
  float motor_b_mps_per_us = 0.048278f;
  float motor_c_mps = -47.94f;
  float esc_neutral_us = 1500.0f;
  float esc_max_us = 2000.0f;
  // Steering: 12 us per degree about 1480 us, limited to 1200..1800 us.
  float servo_center_us = 1480.0f;
  float servo_scale_us_per_rad = 687.5494f;
  float servo_min_us = 1200.0f;
  float servo_max_us = 1800.0f;
  float servo_slew_rad_per_s = 5.0f;
  float command_timeout_ms = 100.0f;
  float disarm_timeout_ms = 500.0f;
  float failsafe_decel_mps2 = 2.0f;
  // The original ran its loop at 100 ms; 10 ms keeps the loop well inside the ESC's 20 ms frame.
  float loop_period_ms = 10.0f;
  float telemetry_period_ms = 20.0f;
  // 60 edges per wheel revolution (x2 decoding of a 30-slot disc) on a 0.085 m wheel.
  float encoder_counts_per_rev = 60.0f;
  float wheel_diameter_m = 0.085f;
  float speed_filter_hz = 10.0f;
  float zero_speed_timeout_ms = 250.0f;
  float truck_id = 0.0f;
  // No brake by default: an e-stop leaves the ESC at neutral.
  float esc_brake_us = 0.0f;
  float estop_brake_ms = 0.0f;
  // A stop keeps the wheels' angle until the encoder reads less than this (a stop never
  // straightens the wheels of a rolling truck); the encoder resolves about 0.02 m/s (one edge in
  // its 250 ms zero-speed timeout).
  float standstill_mps = 0.03f;

  // The defaults for one truck: its Table II motor map. Trucks beyond 2 get truck 0's.
  static Params ForTruck(std::uint32_t truck_id);
};

struct ParamSpec {
  float Params::*field;
  cyclops_link_ParamId id;
  float min;
  float max;
  // Changes only while the outputs are neutral (not ARMED or FAILSAFE).
  bool disarmed_only;
  bool integer;
};

// The parameter table: one entry per ParamId, in id order.
std::span<const ParamSpec> ParamSpecs();
const ParamSpec* FindParamSpec(cyclops_link_ParamId id);

// Checks relations between parameters that single ranges cannot express.
bool ParamsConsistent(const Params& params);

// Applies `value` to `params` if it is finite, in range, allowed in the current state and leaves
// the set consistent; otherwise leaves `params` unchanged and says why.
cyclops_link_ParamStatus SetParam(Params& params, cyclops_link_ParamId id, float value,
                                  bool outputs_live);
std::optional<float> GetParam(const Params& params, cyclops_link_ParamId id);

}  // namespace cyclops::fw
