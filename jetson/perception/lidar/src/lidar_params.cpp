#include "cyclops/perception/lidar_params.hpp"

#include <string>

#include "cyclops/common/param_spec.hpp"

namespace cyclops::perception {
namespace {

using P = LidarTrackerParams;

std::optional<ParamError> Relations(const P& p) {
  if (p.keep_half_width_m < p.lane_half_width_m) {
    return ParamError{"keep_half_width_m", "must be at least lane_half_width_m (" +
                                               std::to_string(p.lane_half_width_m) + ")"};
  }
  if (!(p.min_gap_m < p.max_gap_m)) {
    return ParamError{"max_gap_m",
                      "must be greater than min_gap_m (" + std::to_string(p.min_gap_m) + ")"};
  }
  if (p.reacquire_gate_m < p.association_gate_m) {
    return ParamError{"reacquire_gate_m", "must be at least association_gate_m (" +
                                              std::to_string(p.association_gate_m) + ")"};
  }
  return std::nullopt;
}

constexpr auto kOpenMin = ParamBounds::kOpenMin;

const ParamSpec<P> kRows[] = {
    {"mount_yaw_deg", [](P& p) -> double& { return p.mount_yaw_rad; }, "deg", -180.0, 180.0,
     "the sensor's forward relative to the truck's", kDegToRad},
    {"sector_half_angle_deg", [](P& p) -> double& { return p.sector_half_angle_rad; }, "deg", 0.0,
     180.0, "beams kept within this angle of the truck's forward", kDegToRad, kOpenMin},
    {"breakpoint_incidence_deg", [](P& p) -> double& { return p.breakpoint_incidence_rad; }, "deg",
     0.0, 90.0, "lambda of the adaptive breakpoint detector", kDegToRad, ParamBounds::kOpen},
    {"range_sigma_m", [](P& p) -> double& { return p.range_sigma_m; }, "m", 0.0, 1.0,
     "sigma_r, the range noise of the breakpoint detector"},
    {"min_group_points", [](P& p) -> int& { return p.min_group_points; }, "", 2.0, 1000.0,
     "smaller groups are dropped"},
    {"max_beam_gap", [](P& p) -> int& { return p.max_beam_gap; }, "", 0.0, 100.0,
     "missing returns that may still join two points"},
    {"split_distance_m", [](P& p) -> double& { return p.split_distance_m; }, "m", 0.0, 1.0,
     "split where a point lies farther from the group's line", 1.0, kOpenMin},
    {"merge_separation_m", [](P& p) -> double& { return p.merge_separation_m; }, "m", 0.0, 2.0,
     "neighbouring segments' facing ends this close may merge"},
    {"merge_spread_m", [](P& p) -> double& { return p.merge_spread_m; }, "m", 0.0, 1.0,
     "the union's line passes this close to all four ends"},
    {"extend_free_ends", [](P& p) -> bool& { return p.extend_free_ends; }, "", 0.0, 0.0,
     "extend free segment ends by half the point spacing"},
    {"lane_gate", [](P& p) -> bool& { return p.lane_gate; }, "", 0.0, 0.0,
     "targets must lie in the own lane's gate"},
    {"lane_half_width_m", [](P& p) -> double& { return p.lane_half_width_m; }, "m", 0.0, 10.0,
     "the lane gate's half width about the own path", 1.0, kOpenMin},
    {"keep_half_width_m", [](P& p) -> double& { return p.keep_half_width_m; }, "m", 0.0, 10.0,
     "the followed target is kept out to this offset (at least lane_half_width_m)", 1.0, kOpenMin},
    {"min_gap_m", [](P& p) -> double& { return p.min_gap_m; }, "m", -100.0, 100.0,
     "nearest gap a target may have"},
    {"max_gap_m", [](P& p) -> double& { return p.max_gap_m; }, "m", -100.0, 100.0,
     "farthest gap a target may have (above min_gap_m)"},
    {"association_gate_m", [](P& p) -> double& { return p.association_gate_m; }, "m", 0.0, 5.0,
     "predicted-to-measured distance for a match", 1.0, kOpenMin},
    {"reacquire_gate_m", [](P& p) -> double& { return p.reacquire_gate_m; }, "m", 0.0, 5.0,
     "an unmatched target continues on an observation this close (at least the association "
     "gate)",
     1.0, kOpenMin},
    {"birth_hits", [](P& p) -> int& { return p.birth_hits; }, "", 1.0, 100.0,
     "hits before a track may become the target"},
    {"tentative_max_misses", [](P& p) -> int& { return p.tentative_max_misses; }, "", 0.0, 100.0,
     "an unconfirmed track dies on more misses in a row"},
    {"track_timeout_s", [](P& p) -> double& { return p.track_timeout_s; }, "s", 0.0, 10.0,
     "a confirmed track unmeasured this long dies", 1.0, kOpenMin},
    {"accel_noise_mps2", [](P& p) -> double& { return p.accel_noise_mps2; }, "m/s^2", 0.0, 100.0,
     "white-acceleration process noise, one sigma"},
    {"gap_sigma_floor_m", [](P& p) -> double& { return p.gap_sigma_floor_m; }, "m", 0.0, 1.0,
     "measurement sigma floor over the fit's own", 1.0, kOpenMin},
    {"lateral_sigma_m", [](P& p) -> double& { return p.lateral_sigma_m; }, "m", 0.0, 1.0,
     "measurement sigma of the face centre's lateral position", 1.0, kOpenMin},
    {"max_tracks", [](P& p) -> int& { return p.max_tracks; }, "", 1.0, 10000.0,
     "tracks kept at most"},
};

const ParamTable<P> kTable{"lidar_tracker", kRows, Relations};

}  // namespace

const ParamTable<LidarTrackerParams>& LidarTrackerParamTable() {
  return kTable;
}

Status Validate(const LidarTrackerParams& params) {
  return ValidateParams(params, kTable);
}

Result<LidarTrackerParams> ParseLidarTrackerParams(const ConfigNode& node,
                                                   const LidarTrackerParams& defaults) {
  return ParseParams(node, kTable, defaults);
}

}  // namespace cyclops::perception
