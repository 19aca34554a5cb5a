#include <cmath>

#include "cyclops/perception/camera_health.hpp"

namespace cyclops::perception {

Result<CameraHealthParams> ParseCameraHealthParams(const ConfigNode& node) {
  ConfigReader r(node);
  CameraHealthParams p;
  const auto whole_px = [&r](const char* key, int fallback) {
    const double px = r.NumberOr(key, fallback, 1.0, 64.0);
    if (r.ok() && px != std::floor(px)) {
      r.Fail(key, "expected a whole number of pixels");
    }
    return static_cast<int>(px);
  };
  p.row_step_px = whole_px("row_step_px", p.row_step_px);
  p.column_step_px = whole_px("column_step_px", p.column_step_px);
  p.black_mean_max_dn = r.NumberOr("black_mean_max_dn", p.black_mean_max_dn, 0.0, 255.0);
  p.black_latency_s = r.NumberOr("black_latency_s", p.black_latency_s, 0.0, 10.0);
  p.saturated_level_dn = r.NumberOr("saturated_level_dn", p.saturated_level_dn, 1.0, 255.0);
  p.saturated_fraction_min =
      r.NumberOr("saturated_fraction_min", p.saturated_fraction_min, 0.0, 1.0);
  p.saturated_latency_s = r.NumberOr("saturated_latency_s", p.saturated_latency_s, 0.0, 10.0);
  p.low_contrast_std_max_dn =
      r.NumberOr("low_contrast_std_max_dn", p.low_contrast_std_max_dn, 0.0, 128.0);
  p.low_contrast_latency_s =
      r.NumberOr("low_contrast_latency_s", p.low_contrast_latency_s, 0.0, 10.0);
  p.frozen_mad_max_dn = r.NumberOr("frozen_mad_max_dn", p.frozen_mad_max_dn, 0.0, 255.0);
  p.frozen_min_speed_mps = r.NumberOr("frozen_min_speed_mps", p.frozen_min_speed_mps, 0.0, 10.0);
  p.frozen_latency_s = r.NumberOr("frozen_latency_s", p.frozen_latency_s, 0.0, 10.0);
  p.frame_timeout_s = r.NumberOr("frame_timeout_s", p.frame_timeout_s, 0.001, 10.0);
  p.recovery_s = r.NumberOr("recovery_s", p.recovery_s, 0.0, 10.0);
  if (r.ok() && p.black_mean_max_dn >= p.saturated_level_dn) {
    // Otherwise a frame could be black and saturated at once.
    r.Fail("black_mean_max_dn", "must be below saturated_level_dn");
  }
  if (Status s = r.Finish(); !s.ok()) {
    return s;
  }
  return p;
}

}  // namespace cyclops::perception
