#pragma once

// The simplex safety controller's steering once the camera is lost: follow the preceding
// truck's trailer, whose rear-face centre the lidar still tracks, by pure pursuit from the
// follower's rear axle.
//
// The face is not on the lane: in a turn the trailer cuts inside the path its tractor drove,
// and that path (the lane) is what the follower has to stay on. In a steady turn with the
// preceding tractor's rear axle on radius R = 1/|κ|, its kingpin h behind that axle is on
// sqrt(R² + h²), the trailer axle L behind the kingpin on sqrt(R² + h² - L²), and the rear
// face r behind that axle on sqrt(R² + h² - L² + r²). The face sits R minus that inside the
// path, so the aim point is moved back out by as much. κ is the curvature the preceding
// truck drives now (V2V); the face is close enough behind it that in the turns the trucks
// drive it is the curvature at the face too.
//
// Frames: x forward, y left; curvature and steering positive to the left. The aim point is
// (lidar_forward_m + gap, lateral - offtracking) from the rear axle, and the steering is the
// kinematic bicycle's for the arc through it, δ = atan(wheelbase · 2y / (x² + y²)), limited
// in angle and rate. Pure pursuit of a point on a circle settles on that circle, which is why
// the aim point must be on the lane and not on the trailer.

#include "cyclops/common/param_spec.hpp"
#include "cyclops/interfaces/truck_geometry.hpp"

namespace cyclops::control {

// The follower's lidar and wheelbase, and the preceding truck's trailer (for its off-tracking),
// come from the truck geometry: the platoon's trucks are alike.
struct TrailerFollowParams {
  double max_steer_rad = 0.5;
  double max_steer_rate_rad_per_s = 3.0;
};

// Every key of the section `trailer_follow`, its unit and range (docs/params.md lists them).
const ParamTable<TrailerFollowParams>& TrailerFollowParamTable();

struct TrailerFollowInput {
  double gap_m = 0.0;                 // lidar to the face centre, along the follower's x axis
  double lateral_m = 0.0;             // the face centre's y in the follower's frame
  double path_curvature_per_m = 0.0;  // what the preceding truck drives; 0 when unknown
};

struct TrailerFollowOutput {
  double steer_rad = 0.0;
  double aim_lateral_m = 0.0;  // y of the aim point: lateral_m corrected for the off-tracking
  double offtracking_m = 0.0;  // OffTracking() for the input curvature
};

class TrailerFollow {
 public:
  explicit TrailerFollow(TrailerFollowParams params = {}, TruckGeometry geometry = {})
      : params_(params), geometry_(geometry) {}

  TrailerFollowOutput Update(const TrailerFollowInput& input, double dt_s);
  // Starts the rate limit from `steer_rad`, the angle in force at the hand-over from lane
  // keeping, so that the switch does not jerk the steering.
  void Reset(double steer_rad = 0.0) { steer_rad_ = steer_rad; }
  double steer_rad() const { return steer_rad_; }
  const TrailerFollowParams& params() const { return params_; }
  const TruckGeometry& geometry() const { return geometry_; }

  // The face centre's lateral offset from the path the preceding tractor drives (left
  // positive), in a steady turn of curvature `curvature_per_m`: toward the inside, so with
  // the sign of the curvature; 0 on a straight. The aim point is the face minus this.
  static double OffTracking(double curvature_per_m, const TruckGeometry& geometry);

 private:
  TrailerFollowParams params_;
  TruckGeometry geometry_;
  double steer_rad_ = 0.0;
};

}  // namespace cyclops::control
