#pragma once

// Camera health, checked on every frame (ARCHITECTURE 3, step 2): frozen, black, saturated and
// low-contrast frames, and frames that stop coming. Each fault is raised only once its
// condition has held for its own latency, and cleared once it has been absent for recovery_s,
// so a single odd frame neither raises nor clears one.
//
//   CameraHealth health(params);
//   on each frame:  status = health.Update(frame, frame_stamp_s, speed_mps);
//   on each cycle:  status = health.Check(now_s);   // the timeout, when no frame comes
//
// Statistics come from a grid of samples: every column_step_px-th pixel of every
// row_step_px-th row. The default, every pixel of every 16th row, is 1/16 of a 640 x 480 frame
// (19200 samples, 30 whole rows from top to bottom). That is safe because every fault here is a
// property of the whole frame: the samples' mean and standard deviation are within a fraction
// of a DN of the full frame's for any natural image, and a frozen frame repeats exactly at
// every sample. A live sensor's noise (>= 1-2 DN) gives a mean absolute difference of 1-3 DN
// over 19200 samples, tens of standard errors away from the 0.5 DN frozen threshold, while a
// repeated buffer gives exactly 0. Only a change confined to less than the grid's spacing could
// be missed, and no fault here is that small.
// Whole rows rather than a square grid of every 4th pixel (the same count): they are
// contiguous, so a frame's samples touch a quarter of the cache lines, and a renderer that
// draws only the pixels read (the simulator's) draws them as runs, not one by one.

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "cyclops/common/config.hpp"
#include "cyclops/common/param_spec.hpp"
#include "cyclops/common/status.hpp"

namespace cyclops::perception {

// Bits of CameraHealthStatus::faults.
enum CameraFault : std::uint32_t {
  kCameraFrozen = 1U << 0,
  kCameraBlack = 1U << 1,
  kCameraSaturated = 1U << 2,
  kCameraLowContrast = 1U << 3,
  kCameraTimeout = 1U << 4,
};

struct CameraHealthParams {
  // Sample every column_step_px-th pixel of every row_step_px-th row.
  int row_step_px = 16;
  int column_step_px = 1;
  // Black: mean below this (lens cap, dead sensor, exposure at minimum).
  double black_mean_max_dn = 15.0;
  double black_latency_s = 0.1;
  // Saturated: more than this fraction of the samples at or above saturated_level_dn (sun in
  // the lens, exposure runaway).
  double saturated_level_dn = 250.0;
  double saturated_fraction_min = 0.6;
  double saturated_latency_s = 0.1;
  // Low contrast: standard deviation below this (fogged or smeared lens, a uniform view) when
  // the frame is neither black nor saturated, which explain it already.
  double low_contrast_std_max_dn = 4.0;
  double low_contrast_latency_s = 0.3;
  // Frozen: mean absolute difference to the previous frame below this while the truck moves
  // faster than frozen_min_speed_mps (standing still, an unchanging view is normal), or a
  // frame stamp that does not advance (at any speed: that is a stale buffer, not a view).
  double frozen_mad_max_dn = 0.5;
  double frozen_min_speed_mps = 0.05;
  double frozen_latency_s = 0.3;
  // Timeout: no frame for this long.
  double frame_timeout_s = 0.2;
  // A raised fault clears once its condition has been absent this long (timeouts clear on the
  // next frame).
  double recovery_s = 0.1;
};

// Every key of the section `camera_health`, its unit and range (docs/params.md lists them).
const ParamTable<CameraHealthParams>& CameraHealthParamTable();
// Refuses values out of range; the message names the key.
Status Validate(const CameraHealthParams& params);
// Every key optional (over `defaults`); ranges checked, unknown keys refused, the key named.
Result<CameraHealthParams> ParseCameraHealthParams(const ConfigNode& node,
                                                   const CameraHealthParams& defaults = {});

struct CameraFrameStats {
  double mean_dn = 0.0;
  double std_dn = 0.0;
  double saturated_fraction = 0.0;
  // To the previous frame's samples; none for the first frame or after a size change.
  std::optional<double> mean_abs_diff_dn;
};

struct CameraHealthStatus {
  bool healthy = true;
  std::uint32_t faults = 0;  // CameraFault bits
  // When `faults` last changed (the monitor's clock, s).
  double since_s = 0.0;
  // Of the last frame accepted.
  CameraFrameStats stats;
};

class CameraHealth {
 public:
  explicit CameraHealth(const CameraHealthParams& params = {});

  // One frame: 8-bit gray, BGR or BGRA, any size. `stamp_s` is the frame's capture time;
  // `speed_mps` the truck's speed then. An empty or other-typed frame is not a frame: it is
  // ignored, so that the timeout catches a camera that delivers only those.
  CameraHealthStatus Update(const cv::Mat& frame, double stamp_s, double speed_mps);
  // The status at `now_s` (raises the timeout when frames stop); call it every cycle.
  CameraHealthStatus Check(double now_s);

  // 255 at the pixels of a frame of `size` that the monitor reads (its grid), 0 elsewhere: a
  // renderer that draws only what is read must draw these.
  cv::Mat PixelsRead(cv::Size size) const;

  const CameraHealthStatus& status() const { return status_; }
  const CameraHealthParams& params() const { return params_; }

 private:
  // A condition that must hold for `latency` to raise its fault and be absent for `recovery`
  // to clear it.
  struct Debounce {
    std::optional<double> onset_s;
    std::optional<double> clear_onset_s;
    bool active = false;
    void Step(bool condition, double now_s, double latency_s, double recovery_s);
  };

  // Samples the grid into samples_ (gray levels) and fills stats; false for an unusable frame.
  bool Sample(const cv::Mat& frame, CameraFrameStats& stats);
  void Advance(double now_s);
  CameraHealthStatus Publish(double now_s);

  CameraHealthParams params_;
  std::vector<std::uint8_t> samples_;
  std::vector<std::uint8_t> previous_;
  cv::Size previous_size_;
  int previous_type_ = -1;
  std::optional<double> start_s_;
  std::optional<double> last_stamp_s_;
  // When the last frame arrived, on the monitor's clock (a stale frame still arrives).
  std::optional<double> last_arrival_s_;
  double clock_s_ = 0.0;
  Debounce frozen_;
  Debounce black_;
  Debounce saturated_;
  Debounce low_contrast_;
  CameraHealthStatus status_;
};

}  // namespace cyclops::perception
