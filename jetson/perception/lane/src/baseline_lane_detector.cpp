#include "cyclops/perception/baseline_lane_detector.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

namespace cyclops::perception {
namespace {

// The original's warped image is 640 x 480 px over 0.77 m x 0.98 m of floor (reference §2.2),
// from 0.26 m (row 480) to 1.24 m (row 0) ahead of the lidar, centred on the truck's axis. Its
// pixel constants become metres at those scales, so the algorithm sees the same floor whatever
// our view's resolution.
constexpr double kOriginalColumnPxPerM = 831.17;
constexpr double kOriginalRowPxPerM = 489.8;
constexpr double kOriginalHalfWidthM = 320.0 / kOriginalColumnPxPerM;  // 0.385 m
constexpr double kOriginalNearOfLidarM = 0.26;
constexpr double kOriginalFarOfLidarM = 1.24;
// Histogram rows 240-479: the near 0.49 m.
constexpr double kHistogramFarOfLidarM = kOriginalNearOfLidarM + 240.0 / kOriginalRowPxPerM;
// Bases: argmax over columns [100, 320) and [320, 540), i.e. up to 0.265 m either side.
constexpr double kBaseOuterM = 220.0 / kOriginalColumnPxPerM;
constexpr int kWindows = 9;
constexpr double kWindowMarginM = 60.0 / kOriginalColumnPxPerM;  // half width, 0.072 m
// min_pix 15 of the original's pixels, as floor area (3.7 cm²): a window needs more.
constexpr double kMinPixAreaM2 = 15.0 / (kOriginalColumnPxPerM * kOriginalRowPxPerM);
// OpenCV's sigma for a 5x5 Gaussian given sigma 0: 0.3 * ((5 - 1) / 2 - 1) + 0.8.
constexpr double kBlurSigmaPx = 1.1;
constexpr double kThresholdDn = 128.0;
// With one line, the centre is taken half a lane width across it.
constexpr double kLaneWidthM = 0.35;
// The dynamic ROI cuts only for lidar gaps in this open band (reference §2.7).
constexpr double kCutMinGapM = 0.30;
constexpr double kCutMaxGapM = 1.24;
// The original's trust row 320: 1.24 - 320 / 489.8 m ahead of the lidar.
constexpr double kTrustOfLidarM = kOriginalFarOfLidarM - 320.0 / kOriginalRowPxPerM;

}  // namespace

BaselineLaneDetector::BaselineLaneDetector(BirdsEyeView view, double preview_m, bool row_cut_roi,
                                           double lidar_forward_m)
    : view_(std::move(view)),
      preview_m_(preview_m),
      lidar_forward_m_(lidar_forward_m),
      row_cut_roi_(row_cut_roi) {
  const int w = view_.width_px();
  column_begin_ =
      std::clamp(static_cast<int>(std::ceil(view_.ColumnOfLeft(kOriginalHalfWidthM) - 1e-9)), 0, w);
  column_end_ = std::clamp(
      static_cast<int>(std::floor(view_.ColumnOfLeft(-kOriginalHalfWidthM) + 1e-9)) + 1, 0, w);
  margin_px_ = kWindowMarginM * view_.column_px_per_m();
  min_pixels_ = kMinPixAreaM2 * view_.column_px_per_m() * view_.row_px_per_m();
  detection_.reject_reason = "no fit yet";
}

const LaneDetection& BaselineLaneDetector::Process(const cv::Mat& frame, double stamp_s,
                                                   const std::optional<Occluder>& occluder) {
  detection_.stamp_s = stamp_s;
  detection_.age_s = last_fit_s_ ? stamp_s - *last_fit_s_ : std::numeric_limits<double>::infinity();
  Binarise(frame);
  const double lidar_m = lidar_forward_m_;
  const double near_m = lidar_m + kOriginalNearOfLidarM;
  double far_m = lidar_m + kOriginalFarOfLidarM;
  if (row_cut_roi_ && occluder) {
    const double gap_m = occluder->face_x_m - lidar_m;
    if (gap_m > kCutMinGapM && gap_m < kCutMaxGapM) {
      far_m = occluder->face_x_m;
    }
  }
  const std::optional<int> left_base = FindBase(true, near_m);
  const std::optional<int> right_base = FindBase(false, near_m);
  if (!left_base || !right_base) {
    return detection_;  // the original returns early: every old coefficient stays in use
  }
  left_samples_.clear();
  right_samples_.clear();
  SlidingWindows(*left_base, near_m, far_m, left_samples_);
  SlidingWindows(*right_base, near_m, far_m, right_samples_);
  const LaneLine left = Fit(left_samples_);
  const LaneLine right = Fit(right_samples_);
  if (!left.found && !right.found) {
    return detection_;  // nothing to fit: the old centre stays
  }
  detection_.left = left;
  detection_.right = right;
  if (left.found && right.found) {
    for (std::size_t i = 0; i < 3; ++i) {
      detection_.centre.c[i] = 0.5 * (left.fit.c[i] + right.fit.c[i]);
    }
  } else {
    detection_.centre = left.found ? left.fit : right.fit;
    detection_.centre.c[0] += left.found ? -0.5 * kLaneWidthM : 0.5 * kLaneWidthM;
  }
  last_fit_s_ = stamp_s;
  detection_.age_s = 0.0;
  Evaluate();
  return detection_;
}

void BaselineLaneDetector::Binarise(const cv::Mat& frame) {
  if (frame.channels() == 3) {
    // The original blurs colour and then greys; both are linear, so the order is immaterial.
    view_.Warp(frame, blurred_);
    cv::cvtColor(blurred_, grey_, cv::COLOR_BGR2GRAY);
  } else {
    view_.Warp(frame, grey_);
  }
  // Its 5x5 kernel's sigma, in its pixels, as floor distance, in ours.
  const double sigma_x_px = kBlurSigmaPx / kOriginalColumnPxPerM * view_.column_px_per_m();
  const double sigma_y_px = kBlurSigmaPx / kOriginalRowPxPerM * view_.row_px_per_m();
  cv::GaussianBlur(grey_, blurred_, {0, 0}, sigma_x_px, sigma_y_px);
  cv::threshold(blurred_, binary_, kThresholdDn, 1, cv::THRESH_BINARY);
}

BaselineLaneDetector::Rows BaselineLaneDetector::RowsBetween(double near_m, double far_m) const {
  // Row v's floor is in [near, far) when RowOfForward(far) < v <= RowOfForward(near).
  const int h = view_.height_px();
  const int begin = std::clamp(static_cast<int>(std::floor(view_.RowOfForward(far_m))) + 1, 0, h);
  const int end = std::clamp(static_cast<int>(std::floor(view_.RowOfForward(near_m))) + 1, 0, h);
  return {begin, std::max(begin, end)};
}

std::optional<int> BaselineLaneDetector::FindBase(bool left, double near_m) {
  // The histogram ignores the dynamic ROI, as the original's did: a trailer closer than the
  // histogram's far edge still votes.
  const double lidar_m = lidar_forward_m_;
  const Rows rows = RowsBetween(near_m, lidar_m + kHistogramFarOfLidarM);
  if (rows.end <= rows.begin) {
    return std::nullopt;
  }
  cv::reduce(binary_.rowRange(rows.begin, rows.end), histogram_, 0, cv::REDUCE_SUM, CV_32S);
  const std::int32_t* counts = histogram_.ptr<std::int32_t>(0);
  std::int32_t best = 0;
  std::optional<int> best_u;
  for (int u = column_begin_; u < column_end_; ++u) {
    // Left: columns [100, 320) of the original, so the axis itself belongs to the right.
    const double y_m = view_.LeftOfColumn(u);
    const bool in_range =
        left ? (y_m > 0.0 && y_m <= kBaseOuterM) : (y_m <= 0.0 && y_m > -kBaseOuterM);
    if (in_range && counts[u] > best) {
      best = counts[u];
      best_u = u;
    }
  }
  return best_u;  // none where the range is all black
}

void BaselineLaneDetector::SlidingWindows(int base_column, double near_m, double far_m,
                                          std::vector<Sample>& samples) {
  const double height_m = (far_m - near_m) / kWindows;
  double centre = base_column;
  double momentum = 0.0;
  for (int k = 0; k < kWindows; ++k) {
    const Rows rows = RowsBetween(near_m + k * height_m, near_m + (k + 1) * height_m);
    const int lo =
        std::clamp(static_cast<int>(std::lround(centre - margin_px_)), column_begin_, column_end_);
    const int hi =
        std::clamp(static_cast<int>(std::lround(centre + margin_px_)), column_begin_, column_end_);
    window_.clear();
    std::int64_t total = 0;
    std::int64_t column_sum = 0;
    for (int v = rows.begin; v < rows.end; ++v) {
      const std::uint8_t* row = binary_.ptr<std::uint8_t>(v);
      std::int64_t count = 0;
      std::int64_t columns = 0;
      for (int u = lo; u < hi; ++u) {
        count += row[u];
        columns += static_cast<std::int64_t>(row[u]) * u;
      }
      if (count > 0) {
        // One sample per row: the mean column of the row's pixels in the window.
        const double u_mean = static_cast<double>(columns) / static_cast<double>(count);
        window_.push_back({view_.ForwardOfRow(v), view_.LeftOfColumn(u_mean)});
        total += count;
        column_sum += columns;
      }
    }
    if (static_cast<double>(total) > min_pixels_) {
      samples.insert(samples.end(), window_.begin(), window_.end());
      const double next = static_cast<double>(column_sum) / static_cast<double>(total);
      momentum = next - centre;
      centre = next;
    } else {
      centre += momentum;
    }
  }
}

LaneLine BaselineLaneDetector::Fit(const std::vector<Sample>& samples) {
  // The original fits column(row) in pixels; both are affine in our metres, so an unweighted
  // fit of y(x) is the same curve. Fitted about the mean x to keep it well conditioned.
  LaneLine line;
  if (samples.size() < 3) {
    return line;
  }
  double x_mean = 0.0;
  double x_lo = std::numeric_limits<double>::infinity();
  double x_hi = -x_lo;
  for (const Sample& s : samples) {
    x_mean += s.x_m;
    x_lo = std::min(x_lo, s.x_m);
    x_hi = std::max(x_hi, s.x_m);
  }
  x_mean /= static_cast<double>(samples.size());
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const Sample& s : samples) {
    const double d = s.x_m - x_mean;
    const Eigen::Vector3d phi(1.0, d, d * d);
    a += phi * phi.transpose();
    b += s.y_m * phi;
  }
  const Eigen::Vector3d k = a.colPivHouseholderQr().solve(b);
  double sq = 0.0;
  for (const Sample& s : samples) {
    const double d = s.x_m - x_mean;
    const double r = s.y_m - (k[0] + k[1] * d + k[2] * d * d);
    sq += r * r;
  }
  line.found = true;
  line.samples = static_cast<int>(samples.size());
  line.residual_m = std::sqrt(sq / static_cast<double>(samples.size()));
  line.x_near_m = x_lo;
  line.x_far_m = x_hi;
  line.fit.c = {k[0] - k[1] * x_mean + k[2] * x_mean * x_mean, k[1] - 2.0 * k[2] * x_mean, k[2]};
  return line;
}

void BaselineLaneDetector::Evaluate() {
  // As LaneDetector::Evaluate, without its checks or its filter (the original had neither).
  LaneDetection& d = detection_;
  d.valid = true;
  d.state = LaneState::kTracking;
  d.reject_reason.clear();
  d.confidence = 1.0;
  // The original's e1 takes the chord from its preview row to its trust row (0.59 m ahead of
  // the lidar), not the tangent at the preview.
  const double trust_m = lidar_forward_m_ + kTrustOfLidarM;
  const double slope = (d.centre.At(preview_m_) - d.centre.At(trust_m)) / (preview_m_ - trust_m);
  const double offset = d.centre.At(preview_m_);
  d.preview_error_m = -offset * std::cos(std::atan(slope));
  d.heading_error_rad = -std::atan(slope);
  d.curvature_per_m = d.centre.Curvature(preview_m_);
  d.preview_angle_rad = std::atan2(offset, preview_m_);
}

}  // namespace cyclops::perception
