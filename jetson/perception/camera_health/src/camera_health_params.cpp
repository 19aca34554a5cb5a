#include "cyclops/common/param_spec.hpp"
#include "cyclops/perception/camera_health.hpp"

namespace cyclops::perception {
namespace {

using P = CameraHealthParams;

std::optional<ParamError> Relations(const P& p) {
  if (p.black_mean_max_dn >= p.saturated_level_dn) {
    // Otherwise a frame could be black and saturated at once.
    return ParamError{"black_mean_max_dn", "must be below saturated_level_dn"};
  }
  return std::nullopt;
}

const ParamSpec<P> kRows[] = {
    {"row_step_px", [](P& p) -> int& { return p.row_step_px; }, "px", 1.0, 64.0,
     "sample every n-th row"},
    {"column_step_px", [](P& p) -> int& { return p.column_step_px; }, "px", 1.0, 64.0,
     "sample every n-th pixel of a sampled row"},
    {"black_mean_max_dn", [](P& p) -> double& { return p.black_mean_max_dn; }, "DN", 0.0, 255.0,
     "black: mean below this"},
    {"black_latency_s", [](P& p) -> double& { return p.black_latency_s; }, "s", 0.0, 10.0,
     "black: held this long to raise"},
    {"saturated_level_dn", [](P& p) -> double& { return p.saturated_level_dn; }, "DN", 1.0, 255.0,
     "saturated: a sample at or above this is saturated"},
    {"saturated_fraction_min", [](P& p) -> double& { return p.saturated_fraction_min; }, "", 0.0,
     1.0, "saturated: more than this fraction of the samples"},
    {"saturated_latency_s", [](P& p) -> double& { return p.saturated_latency_s; }, "s", 0.0, 10.0,
     "saturated: held this long to raise"},
    {"low_contrast_std_max_dn", [](P& p) -> double& { return p.low_contrast_std_max_dn; }, "DN",
     0.0, 128.0, "low contrast: standard deviation below this"},
    {"low_contrast_latency_s", [](P& p) -> double& { return p.low_contrast_latency_s; }, "s", 0.0,
     10.0, "low contrast: held this long to raise"},
    {"frozen_mad_max_dn", [](P& p) -> double& { return p.frozen_mad_max_dn; }, "DN", 0.0, 255.0,
     "frozen: mean absolute difference to the previous frame below this"},
    {"frozen_min_speed_mps", [](P& p) -> double& { return p.frozen_min_speed_mps; }, "m/s", 0.0,
     10.0, "frozen: only while the truck moves faster than this"},
    {"frozen_latency_s", [](P& p) -> double& { return p.frozen_latency_s; }, "s", 0.0, 10.0,
     "frozen: held this long to raise"},
    {"frame_timeout_s", [](P& p) -> double& { return p.frame_timeout_s; }, "s", 0.001, 10.0,
     "timeout: no frame for this long"},
    {"recovery_s", [](P& p) -> double& { return p.recovery_s; }, "s", 0.0, 10.0,
     "a raised fault clears once its condition has been absent this long"},
};

const ParamTable<P> kTable{"camera_health", kRows, Relations};

}  // namespace

const ParamTable<CameraHealthParams>& CameraHealthParamTable() {
  return kTable;
}

Status Validate(const CameraHealthParams& params) {
  return ValidateParams(params, kTable);
}

Result<CameraHealthParams> ParseCameraHealthParams(const ConfigNode& node,
                                                   const CameraHealthParams& defaults) {
  return ParseParams(node, kTable, defaults);
}

}  // namespace cyclops::perception
