#include "cyclops/perception/camera_health.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "camera_health_kernels.hpp"

namespace cyclops::perception {
namespace {

// Latency comparisons tolerate rounding in sums of frame periods (0.1 s after 3 frames at
// 30 Hz must count as 0.1 s).
constexpr double kTimeEpsilon_s = 1e-9;

// BT.601 luma in 8-bit fixed point, the weights cv::cvtColor uses for BGR to gray.
inline std::uint8_t Luma(const std::uint8_t* bgr) {
  return static_cast<std::uint8_t>((29U * bgr[0] + 150U * bgr[1] + 77U * bgr[2] + 128U) >> 8U);
}

using health::ChunkSums;
using health::kChunk;

// The loop built for the baseline, where the CPU family has no wider vectors.
namespace portable {
#define CYCLOPS_LOOPS_TARGET
#include "camera_health_loops.inc"
#undef CYCLOPS_LOOPS_TARGET
}  // namespace portable

ChunkSums SumChunk(const std::uint8_t* samples, const std::uint8_t* previous, std::size_t n,
                   std::uint32_t level) {
  static const health::Kernels* const vectors = health::VectorKernels(VectorWidth::k512);
  return vectors != nullptr ? vectors->sum_chunk(samples, previous, n, level)
                            : portable::SumChunk(samples, previous, n, level);
}

}  // namespace

void CameraHealth::Debounce::Step(bool condition, double now_s, double latency_s,
                                  double recovery_s) {
  if (condition) {
    clear_onset_s.reset();
    if (!onset_s) {
      onset_s = now_s;
    }
    if (now_s - *onset_s + kTimeEpsilon_s >= latency_s) {
      active = true;
    }
    return;
  }
  onset_s.reset();
  if (!active) {
    return;
  }
  if (!clear_onset_s) {
    clear_onset_s = now_s;
  }
  if (now_s - *clear_onset_s + kTimeEpsilon_s >= recovery_s) {
    active = false;
    clear_onset_s.reset();
  }
}

CameraHealth::CameraHealth(const CameraHealthParams& params) : params_(params) {
  params_.row_step_px = std::max(1, params_.row_step_px);
  params_.column_step_px = std::max(1, params_.column_step_px);
}

bool CameraHealth::Sample(const cv::Mat& frame, CameraFrameStats& stats) {
  const int channels = frame.channels();
  if (frame.empty() || frame.depth() != CV_8U || frame.dims != 2 ||
      (channels != 1 && channels != 3 && channels != 4)) {
    return false;
  }
  const int row_step = params_.row_step_px;
  const int column_step = params_.column_step_px;
  // Offset by half a step so the grid is centred rather than hugging the top-left border.
  const int x0 = std::min(column_step / 2, frame.cols - 1);
  const int y0 = std::min(row_step / 2, frame.rows - 1);
  const auto per_row = static_cast<std::size_t>((frame.cols - 1 - x0) / column_step) + 1;
  const auto rows = static_cast<std::size_t>((frame.rows - 1 - y0) / row_step) + 1;
  samples_.resize(per_row * rows);
  std::uint8_t* out = samples_.data();
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(column_step) * channels;
  for (int y = y0; y < frame.rows; y += row_step) {
    const std::uint8_t* in =
        frame.ptr<std::uint8_t>(y) + static_cast<std::ptrdiff_t>(x0) * channels;
    if (channels == 1 && column_step == 1) {
      out = std::copy_n(in, per_row, out);
    } else if (channels == 1) {
      for (std::size_t i = 0; i < per_row; ++i, in += stride) {
        *out++ = *in;
      }
    } else {
      for (std::size_t i = 0; i < per_row; ++i, in += stride) {
        *out++ = Luma(in);
      }
    }
  }

  // Integer sums: exact, and cheaper than doubles on the Jetson's cores.
  std::uint64_t sum = 0;
  std::uint64_t sum_sq = 0;
  std::uint64_t saturated = 0;
  std::uint64_t abs_diff = 0;
  const auto level = static_cast<std::uint32_t>(std::clamp(params_.saturated_level_dn, 0.0, 256.0));
  const bool comparable = frame.size() == previous_size_ && frame.type() == previous_type_ &&
                          previous_.size() == samples_.size();
  for (std::size_t first = 0; first < samples_.size(); first += kChunk) {
    const std::size_t n = std::min(kChunk, samples_.size() - first);
    const ChunkSums s = SumChunk(samples_.data() + first,
                                 comparable ? previous_.data() + first : nullptr, n, level);
    sum += s.sum;
    sum_sq += s.sum_sq;
    saturated += s.saturated;
    abs_diff += s.abs_diff;
  }
  const auto n = static_cast<double>(samples_.size());
  stats.mean_dn = static_cast<double>(sum) / n;
  stats.std_dn =
      std::sqrt(std::max(0.0, static_cast<double>(sum_sq) / n - stats.mean_dn * stats.mean_dn));
  stats.saturated_fraction = static_cast<double>(saturated) / n;

  stats.mean_abs_diff_dn.reset();
  if (comparable) {
    stats.mean_abs_diff_dn = static_cast<double>(abs_diff) / n;
  }
  previous_.swap(samples_);
  previous_size_ = frame.size();
  previous_type_ = frame.type();
  return true;
}

void CameraHealth::Advance(double now_s) {
  if (!start_s_) {
    start_s_ = now_s;
    status_.since_s = now_s;
  }
  clock_s_ = std::max(clock_s_, now_s);
}

cv::Mat CameraHealth::PixelsRead(cv::Size size) const {
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  const int row_step = params_.row_step_px;
  const int column_step = params_.column_step_px;
  const int x0 = std::min(column_step / 2, size.width - 1);
  const int y0 = std::min(row_step / 2, size.height - 1);
  for (int y = y0; y < size.height; y += row_step) {
    for (int x = x0; x < size.width; x += column_step) {
      mask.at<std::uint8_t>(y, x) = 255;
    }
  }
  return mask;
}

CameraHealthStatus CameraHealth::Update(const cv::Mat& frame, double stamp_s, double speed_mps) {
  CameraFrameStats stats;
  if (!Sample(frame, stats)) {
    return Check(stamp_s);
  }
  const bool stale = last_stamp_s_ && stamp_s <= *last_stamp_s_;
  Advance(stamp_s);
  last_arrival_s_ = clock_s_;
  if (!stale) {
    last_stamp_s_ = stamp_s;
  }

  const CameraHealthParams& p = params_;
  const bool black = stats.mean_dn < p.black_mean_max_dn;
  const bool saturated = stats.saturated_fraction > p.saturated_fraction_min;
  const bool low_contrast = !black && !saturated && stats.std_dn < p.low_contrast_std_max_dn;
  // Two frames of a uniform view are alike whatever the camera does, so a frame that is black,
  // saturated or featureless cannot tell frozen from live; its own fault is the diagnosis.
  const bool textured = !black && !saturated && !low_contrast;
  const bool repeated = stats.mean_abs_diff_dn && *stats.mean_abs_diff_dn < p.frozen_mad_max_dn;
  // Standstill only keeps a still scene from raising the fault: a camera found frozen stays
  // frozen until its picture changes, or a truck that stopped for it would drive off again.
  const bool moving = std::fabs(speed_mps) > p.frozen_min_speed_mps;
  const bool frozen = stale || (textured && repeated && (moving || frozen_.active));

  // Onsets on the monitor's clock: a stale frame's own stamp cannot measure how long it lasts.
  black_.Step(black, clock_s_, p.black_latency_s, p.recovery_s);
  saturated_.Step(saturated, clock_s_, p.saturated_latency_s, p.recovery_s);
  low_contrast_.Step(low_contrast, clock_s_, p.low_contrast_latency_s, p.recovery_s);
  if (stale && frozen_.onset_s == std::nullopt && last_stamp_s_) {
    // The content has been the same since the stamp it repeats.
    frozen_.onset_s = *last_stamp_s_;
  }
  frozen_.Step(frozen, clock_s_, p.frozen_latency_s, p.recovery_s);
  status_.stats = stats;
  return Publish(clock_s_);
}

CameraHealthStatus CameraHealth::Check(double now_s) {
  Advance(now_s);
  if (frozen_.active || frozen_.onset_s) {
    // A frozen stream's onset is only re-evaluated when frames come; the clock moves on here.
    frozen_.Step(frozen_.onset_s.has_value(), clock_s_, params_.frozen_latency_s,
                 params_.recovery_s);
  }
  return Publish(clock_s_);
}

CameraHealthStatus CameraHealth::Publish(double now_s) {
  const double last_s = last_arrival_s_.value_or(start_s_.value_or(now_s));
  const bool timeout = now_s - last_s > params_.frame_timeout_s + kTimeEpsilon_s;
  std::uint32_t faults = 0;
  faults |= frozen_.active ? kCameraFrozen : 0U;
  faults |= black_.active ? kCameraBlack : 0U;
  faults |= saturated_.active ? kCameraSaturated : 0U;
  faults |= low_contrast_.active ? kCameraLowContrast : 0U;
  faults |= timeout ? kCameraTimeout : 0U;
  if (faults != status_.faults) {
    status_.faults = faults;
    status_.since_s = now_s;
  }
  status_.healthy = faults == 0;
  return status_;
}

}  // namespace cyclops::perception
