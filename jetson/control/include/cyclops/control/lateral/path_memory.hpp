#pragma once

// The lane's centre path as the truck has seen it ahead, kept in the truck's own odometry frame,
// so that a truck that can no longer see (a lost lane, a blind camera), or whose firmware is
// on its own (a crashed Jetson, a cut cable), still steers along the road for the metre or so
// a stop takes. Every lane estimate leaves one point of the path where its preview point is,
// 1.3 m ahead of the rear axle: by the time the truck has stopped, its rear axle has not
// passed the last point it saw.
//
// Steering along it is pure pursuit of the rear axle: aim at the path point `lookahead_m`
// away, δ = atan(2·L·sin α / ℓ), which on an arc of radius R is exactly atan(L/R). Past the
// last point the path goes on as an arc of the last estimate's curvature.
//
// The stop path (DriveCommand.stop_path_rad) is this steering rolled out on the kinematic
// model: the angle at every plan_step_m of front-wheel (encoder) distance as the truck rolls
// on steered so, which the firmware follows by its encoder when the Jetson falls silent.

#include <cstddef>
#include <deque>
#include <optional>
#include <vector>

#include "cyclops/common/param_spec.hpp"
#include "cyclops/interfaces/truck_geometry.hpp"

namespace cyclops::control {

// The truck's wheelbase comes from its geometry.
struct PathMemoryParams {
  double lookahead_m = 0.6;
  double max_steer_rad = 0.40;
  double spacing_m = 0.02;       // a point closer than this to the last one adds nothing
  double keep_behind_m = 0.5;    // points this far behind the rear axle are forgotten
  double plan_step_m = 0.2;      // the stop path's spacing, in wheel distance
  std::size_t plan_points = 8;   // 1.6 m: a stop from 1.5 m/s coasts about 1.2 m
  double rollout_step_m = 0.02;  // the rollout's integration step
};

// Every key of the section `path_memory`, its unit and range (docs/params.md lists them).
const ParamTable<PathMemoryParams>& PathMemoryParamTable();

class PathMemory {
 public:
  explicit PathMemory(PathMemoryParams params = {}, TruckGeometry geometry = {})
      : params_(params), wheelbase_m_(geometry.wheelbase_m) {}

  // The truck moved `distance_m` along its rear axle's path with its front wheels at
  // `steer_rad` (odometry: the encoder's distance and the servo's angle).
  void Advance(double distance_m, double steer_rad);
  // A lane estimate made `behind_m` of travel ago (the frame's age times the speed): the
  // truck's offset from the centre path (left positive) and its heading relative to the path
  // at `preview_m` ahead of the rear axle, the path's curvature there (left positive), the
  // time it was seen.
  void OnLane(double preview_m, double preview_error_m, double heading_error_rad,
              double curvature_per_m, double t_s, double behind_m = 0.0);
  // Forgets what was seen after `t_s`: a frozen camera's repeated frames show a lane that
  // moves with the truck, until camera health calls the freeze.
  void ForgetSince(double t_s);
  void Clear() { points_.clear(); }

  // Whether any of the path lies ahead of the rear axle.
  bool known() const;
  // The rear axle's offset from the remembered path (left positive), where the path has been
  // seen alongside it: the preview point has since passed there. That is the truck's lateral
  // error as it is, which no extrapolation from the preview point gives where the curvature
  // changes (the entry and exit of a curve). None until the truck has driven past a stretch
  // it saw.
  std::optional<double> OffsetHere() const;
  // The steering that takes the rear axle along the remembered path from where it is now.
  double Steer() const;
  // The steering at each plan_step_m of wheel distance from now (plan_points of them), as the
  // truck rolls on steered by Steer(); empty while nothing is known.
  std::vector<double> StopPath() const;
  const PathMemoryParams& params() const { return params_; }

 private:
  struct Pose {
    double x_m = 0.0;
    double y_m = 0.0;
    double heading_rad = 0.0;
  };
  struct Point {
    double x_m;
    double y_m;
    double heading_rad;
    double curvature_per_m;
    double t_s;
  };

  static Pose Moved(const Pose& from, double distance_m, double curvature_per_m);
  double SteerFrom(const Pose& pose) const;

  PathMemoryParams params_;
  double wheelbase_m_;
  Pose pose_;
  std::deque<Point> points_;
};

}  // namespace cyclops::control
