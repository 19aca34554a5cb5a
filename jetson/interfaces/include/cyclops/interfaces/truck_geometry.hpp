#pragma once

// The truck's shape and where its sensors sit, and the platoon's speed limits: one definition,
// loaded from the truck's YAML (`params: {geometry: ...}`, `max_speed_mps`) or a scenario's
// (`params:`, `max_speed_mps`), and passed to every
// consumer (perception's gates and ROI, trailer following, emergency braking, the simulator's
// bodies and sensors). Positions are in the tractor's rear-axle frame: x forward from the
// tandem centre, y left.

#include "cyclops/common/param_spec.hpp"

namespace cyclops {

// 1/14-scale values from full-size data (MAN TGX 6x4 and a 40 ft container chassis) divided by
// 14 (shared/reference/perception-and-simulation.md §4.4); measure a truck to replace them.
struct TruckGeometry {
  double wheelbase_m = 0.31;       // L0: front axle to tandem centre
  double hitch_offset_m = -0.03;   // M: kingpin behind the tandem centre (negative: ahead)
  double trailer_length_m = 0.64;  // L1: kingpin to the trailer's axle-group centre
  double tractor_front_m = 0.10;   // front bumper ahead of the front axle
  double tractor_rear_m = 0.10;    // tractor frame behind the tandem centre
  double tractor_width_m = 0.179;
  double trailer_front_m = 0.05;  // trailer body ahead of the kingpin
  double trailer_rear_m = 0.20;   // trailer body behind its axle group (the rear overhang)
  double trailer_width_m = 0.174;
  double trailer_height_m = 0.185;
  // The lidar (the cabin, under the roof): gaps are measured from here.
  double lidar_forward_m = 0.30;
};

struct PlatoonLimits {
  // V_r^max (paper: 1.4 m/s): the leader's speed profile limit and every follower's reference
  // saturation.
  double max_reference_mps = 1.4;
  // The fastest the platform is validated for (the fault campaign's top speed): the control
  // centre's highest target, and at least the speed the leader's slow-down zone is sized for.
  double envelope_speed_mps = 1.5;

  // What a configuration may set max_reference_mps to: up to the firmware speed loop's
  // default V^max (firmware-opencr params `speed_max_mps`; sim_world_test checks they agree).
  static constexpr double kLowestReferenceMps = 0.1;
  static constexpr double kHighestReferenceMps = 2.0;
};

// The `geometry` section of a truck file's or a scenario's `params:` (docs/params.md).
const ParamTable<TruckGeometry>& TruckGeometryParamTable();

}  // namespace cyclops
