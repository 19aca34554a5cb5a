#pragma once

// Camera intrinsics as YAML: how cyclops-calibrate stores a calibration and how a truck's
// configuration embeds one (under any key: the parser takes the node).
//
//   width_px: 640
//   height_px: 480
//   fx_px: 329.108
//   fy_px: 329.108
//   cx_px: 320
//   cy_px: 240
//   model: brown                  # or kannala_brandt
//   k: [-0.343, 0.147, -0.0323]   # Brown k1..k3; Kannala-Brandt k1..k4
//   p1: 0                         # Brown's tangential terms (0 for Kannala-Brandt)
//   p2: 0
//   rms_px: 0.21                  # optional: the calibration's reprojection RMS
//
// Or a built-in lens with `preset: wide_lens | original_lv | original_fv1 | original_fv2`; then
// every other key is optional and overrides the preset's value.

#include <optional>
#include <string>
#include <string_view>

#include "cyclops/common/camera_model.hpp"
#include "cyclops/common/config.hpp"

namespace cyclops {

// "brown" / "kannala_brandt".
const char* ToString(LensModel model);

// Unknown keys and bad values are refused with the file and key named.
Result<CameraIntrinsics> ParseCameraIntrinsics(const ConfigNode& node);

// The YAML above; numbers in their shortest exact form, so that parsing gives back the same
// doubles. `comment` (may be empty) becomes leading "# " lines.
std::string FormatCameraIntrinsics(const CameraIntrinsics& intrinsics,
                                   std::optional<double> rms_px = std::nullopt,
                                   std::string_view comment = {});

}  // namespace cyclops
