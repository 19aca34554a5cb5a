#include "cyclops/perception/lidar_params.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace cyclops::perception {
namespace {

constexpr double kRadToDeg = 1.0 / kDegToRad;

Status Bad(const std::string& field, const std::string& reason) {
  return Status(StatusCode::kInvalidArgument, "LidarTrackerParams." + field + ": " + reason);
}

bool Within(double v, double lo, double hi) {
  return v >= lo && v <= hi;
}

// A whole number in [min, max]; the reader has no integer accessor.
int Integer(ConfigReader& r, const std::string& key, int fallback, int min, int max) {
  const std::optional<double> v = r.OptionalNumber(key, min, max);
  if (!v) {
    return fallback;
  }
  if (*v != std::floor(*v)) {
    r.Fail(key, "expected a whole number");
    return fallback;
  }
  return static_cast<int>(*v);
}

}  // namespace

Status Validate(const LidarTrackerParams& p) {
  if (!Within(p.mount_yaw_rad, -std::numbers::pi, std::numbers::pi)) {
    return Bad("mount_yaw_rad", "must be in [-pi, pi]");
  }
  if (!std::isfinite(p.mount_offset.x_m) || !std::isfinite(p.mount_offset.y_m)) {
    return Bad("mount_offset", "must be finite");
  }
  if (!(p.sector_half_angle_rad > 0.0 && p.sector_half_angle_rad <= std::numbers::pi)) {
    return Bad("sector_half_angle_rad", "must be in (0, pi]");
  }
  if (!(p.breakpoint_incidence_rad > 0.0 && p.breakpoint_incidence_rad < 0.5 * std::numbers::pi)) {
    return Bad("breakpoint_incidence_rad", "must be in (0, pi/2)");
  }
  if (!Within(p.range_sigma_m, 0.0, 1.0)) {
    return Bad("range_sigma_m", "must be in [0, 1] m");
  }
  if (p.min_group_points < 2 || p.min_group_points > 1000) {
    return Bad("min_group_points", "must be in [2, 1000]");
  }
  if (p.max_beam_gap < 0 || p.max_beam_gap > 100) {
    return Bad("max_beam_gap", "must be in [0, 100]");
  }
  if (!(p.split_distance_m > 0.0 && p.split_distance_m <= 1.0)) {
    return Bad("split_distance_m", "must be in (0, 1] m");
  }
  if (!Within(p.merge_separation_m, 0.0, 2.0)) {
    return Bad("merge_separation_m", "must be in [0, 2] m");
  }
  if (!Within(p.merge_spread_m, 0.0, 1.0)) {
    return Bad("merge_spread_m", "must be in [0, 1] m");
  }
  if (!(p.lane_half_width_m > 0.0 && p.lane_half_width_m <= 10.0)) {
    return Bad("lane_half_width_m", "must be in (0, 10] m");
  }
  if (!(p.keep_half_width_m >= p.lane_half_width_m && p.keep_half_width_m <= 10.0)) {
    return Bad("keep_half_width_m", "must be in [lane_half_width_m, 10] m");
  }
  if (!Within(p.min_gap_m, -100.0, 100.0) || !Within(p.max_gap_m, -100.0, 100.0)) {
    return Bad("min_gap_m", "min_gap_m and max_gap_m must be in [-100, 100] m");
  }
  if (!(p.min_gap_m < p.max_gap_m)) {
    return Bad("max_gap_m", "must be greater than min_gap_m");
  }
  if (!(p.association_gate_m > 0.0 && p.association_gate_m <= 5.0)) {
    return Bad("association_gate_m", "must be in (0, 5] m");
  }
  if (!(p.reacquire_gate_m >= p.association_gate_m && p.reacquire_gate_m <= 5.0)) {
    return Bad("reacquire_gate_m", "must be in [association_gate_m, 5] m");
  }
  if (p.birth_hits < 1 || p.birth_hits > 100) {
    return Bad("birth_hits", "must be in [1, 100]");
  }
  if (p.tentative_max_misses < 0 || p.tentative_max_misses > 100) {
    return Bad("tentative_max_misses", "must be in [0, 100]");
  }
  if (!(p.track_timeout_s > 0.0 && p.track_timeout_s <= 10.0)) {
    return Bad("track_timeout_s", "must be in (0, 10] s");
  }
  if (!Within(p.accel_noise_mps2, 0.0, 100.0)) {
    return Bad("accel_noise_mps2", "must be in [0, 100] m/s^2");
  }
  if (!(p.gap_sigma_floor_m > 0.0 && p.gap_sigma_floor_m <= 1.0)) {
    return Bad("gap_sigma_floor_m", "must be in (0, 1] m");
  }
  if (!(p.lateral_sigma_m > 0.0 && p.lateral_sigma_m <= 1.0)) {
    return Bad("lateral_sigma_m", "must be in (0, 1] m");
  }
  if (p.max_tracks < 1 || p.max_tracks > 10000) {
    return Bad("max_tracks", "must be in [1, 10000]");
  }
  return Status::Ok();
}

Result<LidarTrackerParams> ParseLidarTrackerParams(const ConfigNode& node) {
  LidarTrackerParams p;
  ConfigReader r(node);
  p.mount_yaw_rad = kDegToRad * r.NumberOr("mount_yaw_deg", p.mount_yaw_rad * kRadToDeg, -180, 180);
  p.mount_offset.x_m = r.NumberOr("mount_x_m", p.mount_offset.x_m, -10.0, 10.0);
  p.mount_offset.y_m = r.NumberOr("mount_y_m", p.mount_offset.y_m, -10.0, 10.0);
  // Ranges one notch inside Validate's where it excludes the bound: the message then says
  // "out of range [..]" with the key, the way every other config error reads.
  p.sector_half_angle_rad = kDegToRad * r.NumberOr("sector_half_angle_deg",
                                                   p.sector_half_angle_rad * kRadToDeg, 0.1, 180);
  p.breakpoint_incidence_rad =
      kDegToRad *
      r.NumberOr("breakpoint_incidence_deg", p.breakpoint_incidence_rad * kRadToDeg, 0.1, 89.0);
  p.range_sigma_m = r.NumberOr("range_sigma_m", p.range_sigma_m, 0.0, 1.0);
  p.min_group_points = Integer(r, "min_group_points", p.min_group_points, 2, 1000);
  p.max_beam_gap = Integer(r, "max_beam_gap", p.max_beam_gap, 0, 100);
  p.split_distance_m = r.NumberOr("split_distance_m", p.split_distance_m, 1e-4, 1.0);
  p.merge_separation_m = r.NumberOr("merge_separation_m", p.merge_separation_m, 0.0, 2.0);
  p.merge_spread_m = r.NumberOr("merge_spread_m", p.merge_spread_m, 0.0, 1.0);
  p.extend_free_ends = r.BoolOr("extend_free_ends", p.extend_free_ends);
  p.lane_gate = r.BoolOr("lane_gate", p.lane_gate);
  p.lane_half_width_m = r.NumberOr("lane_half_width_m", p.lane_half_width_m, 1e-3, 10.0);
  p.keep_half_width_m = r.NumberOr("keep_half_width_m", p.keep_half_width_m, 1e-3, 10.0);
  if (r.ok() && p.keep_half_width_m < p.lane_half_width_m) {
    r.Fail("keep_half_width_m",
           "must be at least lane_half_width_m (" + std::to_string(p.lane_half_width_m) + ")");
  }
  p.min_gap_m = r.NumberOr("min_gap_m", p.min_gap_m, -100.0, 100.0);
  p.max_gap_m = r.NumberOr("max_gap_m", p.max_gap_m, -100.0, 100.0);
  if (r.ok() && !(p.min_gap_m < p.max_gap_m)) {
    r.Fail("max_gap_m", "must be greater than min_gap_m (" + std::to_string(p.min_gap_m) + ")");
  }
  p.association_gate_m = r.NumberOr("association_gate_m", p.association_gate_m, 1e-3, 5.0);
  p.reacquire_gate_m = r.NumberOr("reacquire_gate_m", p.reacquire_gate_m, 1e-3, 5.0);
  if (r.ok() && p.reacquire_gate_m < p.association_gate_m) {
    r.Fail("reacquire_gate_m",
           "must be at least association_gate_m (" + std::to_string(p.association_gate_m) + ")");
  }
  p.birth_hits = Integer(r, "birth_hits", p.birth_hits, 1, 100);
  p.tentative_max_misses = Integer(r, "tentative_max_misses", p.tentative_max_misses, 0, 100);
  p.track_timeout_s = r.NumberOr("track_timeout_s", p.track_timeout_s, 1e-3, 10.0);
  p.accel_noise_mps2 = r.NumberOr("accel_noise_mps2", p.accel_noise_mps2, 0.0, 100.0);
  p.gap_sigma_floor_m = r.NumberOr("gap_sigma_floor_m", p.gap_sigma_floor_m, 1e-6, 1.0);
  p.lateral_sigma_m = r.NumberOr("lateral_sigma_m", p.lateral_sigma_m, 1e-6, 1.0);
  p.max_tracks = Integer(r, "max_tracks", p.max_tracks, 1, 10000);
  Status status = r.Finish();
  if (!status.ok()) {
    return status;
  }
  if (Status valid = Validate(p); !valid.ok()) {
    return Status(valid.code(), node.Where() + ": " + valid.message());
  }
  return p;
}

}  // namespace cyclops::perception
