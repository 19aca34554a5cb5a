#include "cyclops/control/lateral/trailer_follow.hpp"

#include <algorithm>
#include <cmath>

namespace cyclops::control {

double TrailerFollow::OffTracking(double curvature_per_m, const TruckGeometry& geometry) {
  const double h = geometry.hitch_offset_m;
  const double l = geometry.trailer_length_m;
  const double r = geometry.trailer_rear_m;
  // The face is on sqrt(R² + c); R - sqrt(R² + c) = -c / (R + sqrt(R² + c)), times |κ| above
  // and below, stays finite down to a straight and keeps the sign of κ for free. A turn too
  // tight for a steady trailer (R² + c < 0) is clamped to the face at the centre.
  const double c = h * h - l * l + r * r;
  const double k = curvature_per_m;
  return -c * k / (1.0 + std::sqrt(std::max(1.0 + c * k * k, 0.0)));
}

TrailerFollowOutput TrailerFollow::Update(const TrailerFollowInput& input, double dt_s) {
  TrailerFollowOutput out;
  out.offtracking_m = OffTracking(input.path_curvature_per_m, geometry_);
  out.aim_lateral_m = input.lateral_m - out.offtracking_m;

  const double x = geometry_.lidar_forward_m + input.gap_m;
  const double y = out.aim_lateral_m;
  const double range_sq = x * x + y * y;
  // An aim point on the axle gives no arc; hold the angle rather than divide by zero.
  double wanted = steer_rad_;
  if (range_sq > 1e-6) {
    wanted = std::atan(geometry_.wheelbase_m * 2.0 * y / range_sq);
  }
  const double limited = std::clamp(wanted, -params_.max_steer_rad, params_.max_steer_rad);
  const double step = params_.max_steer_rate_rad_per_s * std::max(dt_s, 0.0);
  steer_rad_ = std::clamp(limited, steer_rad_ - step, steer_rad_ + step);
  out.steer_rad = steer_rad_;
  return out;
}

}  // namespace cyclops::control

namespace cyclops::control {
namespace {

// The lidar's place and the trucks' dimensions are the truck's geometry, not rows here.
const ParamSpec<TrailerFollowParams> kTrailerFollowParamsRows[] = {
    {"max_steer_rad", [](TrailerFollowParams& p) -> double& { return p.max_steer_rad; }, "rad", 0.0,
     1.0, "the steering command is clamped to this", 1.0, ParamBounds::kOpenMin},
    {"max_steer_rate_rad_per_s",
     [](TrailerFollowParams& p) -> double& { return p.max_steer_rate_rad_per_s; }, "rad/s", 0.0,
     100.0, "the steering command moves at most this fast", 1.0, ParamBounds::kOpenMin},
};

const ParamTable<TrailerFollowParams> kTrailerFollowParamsTable{"trailer_follow",
                                                                kTrailerFollowParamsRows};

}  // namespace

const ParamTable<TrailerFollowParams>& TrailerFollowParamTable() {
  return kTrailerFollowParamsTable;
}

}  // namespace cyclops::control
