#include "cyclops/perception/lane_detector.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "row_scan.hpp"

namespace cyclops::perception {
namespace {

int Clamp(int v, int lo, int hi) {
  return std::max(lo, std::min(v, hi));
}

}  // namespace

double LanePolynomial::Curvature(double x_m) const {
  const double s = Slope(x_m);
  return 2.0 * c[2] / std::pow(1.0 + s * s, 1.5);
}

const char* ToString(LaneState state) {
  switch (state) {
    case LaneState::kSearching:
      return "searching";
    case LaneState::kTracking:
      return "tracking";
    case LaneState::kLost:
      return "lost";
  }
  return "?";
}

LaneDetector::LaneDetector(BirdsEyeView view, const LaneDetectorParams& params)
    : view_(std::move(view)), params_(params) {
  // An odd box of the configured floor size, at least 3 px.
  box_px_ = std::max(
      3, static_cast<int>(std::lround(params_.adaptive_box_m * view_.column_px_per_m())) | 1);
  // The adaptive threshold compares a pixel with its box's mean: near the edge of what the
  // lens sees, that box holds unseen (black) pixels and the edge would read as paint.
  cv::Mat inner;
  if (params_.binarisation == Binarisation::kAdaptive) {
    cv::erode(view_.valid(), inner, cv::getStructuringElement(cv::MORPH_RECT, {box_px_, box_px_}));
  } else {
    inner = view_.valid();
  }
  cv::threshold(inner, valid_inner_, 127, 1, cv::THRESH_BINARY);
  const bool adaptive = params_.binarisation == Binarisation::kAdaptive;
  const double threshold_dn = adaptive ? params_.adaptive_offset_dn : params_.global_threshold_dn;
  // cv::threshold compares with the threshold's floor. One outside 0..255 (or NaN, from a
  // hand-made params) is left to OpenCV's path, before it is made an int.
  const double threshold_floor_dn = std::floor(threshold_dn);
  if (threshold_floor_dn >= 0.0 && threshold_floor_dn <= 255.0) {
    const ViewBinariser::Params fused{params_.blur_kernel_px, adaptive, box_px_,
                                      static_cast<int>(threshold_floor_dn)};
    if (ViewBinariser::Supports(fused)) {
      binariser_.emplace(fused);
    }
  }
  const auto w = static_cast<std::size_t>(view_.width_px());
  const auto h = static_cast<std::size_t>(view_.height_px());
  histogram_.assign(w, 0);
  debug_.masked.assign(h, {0, 0});
}

const LaneDetection& LaneDetector::Process(const cv::Mat& frame, double stamp_s,
                                           const std::optional<Occluder>& occluder) {
  const LaneDetection previous = detection_;
  const bool prior_usable = previous.valid && stamp_s - previous.stamp_s <= params_.lost_after_s;
  Binarise(frame);
  MaskOccluder(occluder);
  debug_.windows.clear();
  debug_.from_prior = false;
  std::vector<Sample>* side_samples[2] = {&left_samples_, &right_samples_};
  LaneLine lines[2];
  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    const LaneLine& before = left ? previous.left : previous.right;
    std::vector<Sample>& samples = *side_samples[side];
    samples.clear();
    // The curvature this line had, or the lane's, while the lane was being tracked.
    std::optional<double> prior_c2;
    if (prior_usable) {
      prior_c2 = before.found ? before.fit.c[2] : previous.centre.c[2];
    }
    if (prior_usable && before.found) {
      AroundPrior(before.fit, samples, params_.prior_margin_m);
      lines[side] = Fit(samples, prior_c2);
      debug_.from_prior = true;
    }
    if (!lines[side].found) {
      samples.clear();
      if (const auto base = FindBase(left)) {
        SlidingWindows(*base, samples);
        lines[side] = Fit(samples, prior_c2);
      }
    }
  }
  // Two lines that cannot bound one lane: the weaker is searched again beside the stronger.
  if (lines[0].found && lines[1].found && !Consistent(lines[0], lines[1])) {
    (Support(lines[0]) >= Support(lines[1]) ? lines[1] : lines[0]).found = false;
  }
  // A dashed line can leave too little paint for the windows to follow; the other line, one lane
  // width across, says where to look for it.
  for (int side = 0; side < 2; ++side) {
    const LaneLine& other = lines[1 - side];
    if (!lines[side].found && other.found) {
      LanePolynomial sibling = other.fit;
      sibling.c[0] += side == 0 ? params_.lane_width_m : -params_.lane_width_m;
      std::vector<Sample>& samples = *side_samples[side];
      samples.clear();
      // The lane's width is known only to its tolerance: search that far either side.
      AroundPrior(sibling, samples,
                  std::max(params_.prior_margin_m, params_.width_tolerance * params_.lane_width_m));
      lines[side] = Fit(samples, sibling.c[2]);
    }
  }
  detection_.left = lines[0];
  detection_.right = lines[1];
  debug_.left_samples_px.clear();
  debug_.right_samples_px.clear();
  for (const Sample& s : left_samples_) {
    debug_.left_samples_px.emplace_back(s.column, s.row);
  }
  for (const Sample& s : right_samples_) {
    debug_.right_samples_px.emplace_back(s.column, s.row);
  }
  Evaluate(stamp_s);
  return detection_;
}

void LaneDetector::AllowVectors(VectorWidth widest) {
  view_.AllowVectors(widest);
  if (binariser_) {
    binariser_->AllowVectors(widest);
  }
}

void LaneDetector::Reset() {
  detection_ = LaneDetection{};
  last_valid_s_.reset();
}

void LaneDetector::Binarise(const cv::Mat& frame) {
  if (frame.channels() == 3) {
    // Colour is warped first: the view has fewer pixels than the frame.
    view_.Warp(frame, colour_view_);
    const auto& k = params_.colour_weights_bgr;
    const cv::Matx13f weights(static_cast<float>(k[0]), static_cast<float>(k[1]),
                              static_cast<float>(k[2]));
    cv::transform(colour_view_, debug_.view, weights);
  } else {
    view_.Warp(frame, debug_.view);
  }
  if (binariser_) {
    binariser_->Apply(debug_.view, valid_inner_, debug_.binary);
    return;
  }
  if (params_.blur_kernel_px > 1) {
    cv::GaussianBlur(debug_.view, blurred_, {params_.blur_kernel_px, params_.blur_kernel_px}, 0.0);
  } else {
    blurred_ = debug_.view;
  }
  if (params_.binarisation == Binarisation::kAdaptive) {
    cv::boxFilter(blurred_, mean_, CV_8U, {box_px_, box_px_}, {-1, -1}, true, cv::BORDER_REPLICATE);
    cv::subtract(blurred_, mean_, diff_);  // saturates at 0: only brighter than around
    cv::threshold(diff_, debug_.binary, params_.adaptive_offset_dn, 1, cv::THRESH_BINARY);
  } else {
    cv::threshold(blurred_, debug_.binary, params_.global_threshold_dn, 1, cv::THRESH_BINARY);
  }
  cv::bitwise_and(debug_.binary, valid_inner_, debug_.binary);
}

void LaneDetector::MaskOccluder(const std::optional<Occluder>& occluder) {
  const int w = view_.width_px();
  const int h = view_.height_px();
  debug_.first_row = 0;
  std::fill(debug_.masked.begin(), debug_.masked.end(), std::array<int, 2>{0, 0});
  if (!occluder || params_.roi_mode == RoiMode::kStatic) {
    return;
  }
  const double near_face_m = occluder->face_x_m - params_.roi_margin_m;
  const int face_row = Clamp(static_cast<int>(std::ceil(view_.RowOfForward(near_face_m))), 0, h);
  if (params_.roi_mode == RoiMode::kRows) {
    debug_.first_row = face_row;
    for (int v = 0; v < face_row; ++v) {
      std::memset(debug_.binary.ptr<std::uint8_t>(v), 0, static_cast<std::size_t>(w));
    }
    return;
  }
  // The wedge from the camera through the face's edges: everything behind the face inside it
  // may be the trailer's body, nothing outside it can be.
  const CameraPose& cam = view_.calibration().pose;
  const double depth_m = near_face_m - cam.forward_m;
  const double half_m = 0.5 * occluder->width_m;
  const double margin_m = params_.roi_margin_m;
  for (int v = 0; v < face_row; ++v) {
    int lo = 0;
    int hi = w;
    if (depth_m > 0.02) {
      const double ratio = std::max(1.0, (view_.ForwardOfRow(v) - cam.forward_m) / depth_m);
      const double left_m =
          cam.left_m + (occluder->face_y_m + half_m - cam.left_m) * ratio + margin_m;
      const double right_m =
          cam.left_m + (occluder->face_y_m - half_m - cam.left_m) * ratio - margin_m;
      lo = Clamp(static_cast<int>(std::floor(view_.ColumnOfLeft(left_m))), 0, w);
      hi = Clamp(static_cast<int>(std::ceil(view_.ColumnOfLeft(right_m))) + 1, 0, w);
    }
    if (hi > lo) {
      std::memset(debug_.binary.ptr<std::uint8_t>(v) + lo, 0, static_cast<std::size_t>(hi - lo));
      debug_.masked[static_cast<std::size_t>(v)] = {lo, hi};
    }
  }
}

std::optional<int> LaneDetector::FindBase(bool left) {
  const int w = view_.width_px();
  const int h = view_.height_px();
  const int visible = h - debug_.first_row;
  const int rows = std::max(1, static_cast<int>(std::lround(params_.histogram_fraction * visible)));
  if (visible < 4) {
    return std::nullopt;
  }
  const double inner_m = params_.base_inner * params_.lane_width_m;
  const double outer_m = params_.base_outer * params_.lane_width_m;
  const double near_m = left ? outer_m : -inner_m;
  const double far_m = left ? inner_m : -outer_m;
  const int u0 = Clamp(static_cast<int>(std::floor(view_.ColumnOfLeft(near_m))), 0, w);
  const int u1 = Clamp(static_cast<int>(std::ceil(view_.ColumnOfLeft(far_m))) + 1, 0, w);
  const int line_px =
      std::max(1, static_cast<int>(std::lround(params_.line_width_m * view_.column_px_per_m())));
  if (u1 - u0 < line_px) {
    return std::nullopt;
  }
  // Column counts over the histogram rows, in this side's columns only, a window of a line's
  // width summed, so a wide line and a thin one score alike.
  const auto columns = static_cast<std::size_t>(u1 - u0);
  std::fill_n(histogram_.begin() + u0, columns, 0);
  for (int v = h - rows; v < h; ++v) {
    AddToCounts(debug_.binary.ptr<std::uint8_t>(v) + u0, columns, histogram_.data() + u0);
  }
  std::int64_t best = -1;
  int best_u = u0;
  for (int u = u0; u + line_px <= u1; ++u) {
    const auto first = histogram_.begin() + u;
    const std::int64_t sum = std::accumulate(first, first + line_px, std::int64_t{0});
    if (sum > best) {
      best = sum;
      best_u = u;
    }
  }
  if (static_cast<double>(best) < params_.base_min_fill * rows * line_px) {
    return std::nullopt;
  }
  return best_u + line_px / 2;
}

void LaneDetector::SlidingWindows(int base_column, std::vector<Sample>& samples) {
  const int w = view_.width_px();
  const int h = view_.height_px();
  const int visible = h - debug_.first_row;
  const int n = std::max(1, std::min(params_.windows, visible));
  const int window_rows = visible / n;
  const int margin_px =
      std::max(1, static_cast<int>(std::lround(params_.window_margin_m * view_.column_px_per_m())));
  double centre = base_column;
  double momentum = 0.0;
  for (int k = 0; k < n; ++k) {
    const int v1 = h - k * window_rows;
    const int v0 = k == n - 1 ? debug_.first_row : v1 - window_rows;
    const int lo = Clamp(static_cast<int>(std::lround(centre)) - margin_px, 0, w);
    const int hi = Clamp(static_cast<int>(std::lround(centre)) + margin_px + 1, 0, w);
    debug_.windows.emplace_back(lo, v0, hi - lo, v1 - v0);
    std::vector<Sample>& window = window_;
    window.clear();
    std::int64_t total = 0;
    std::int64_t column_sum = 0;
    for (int v = v0; v < v1 && hi > lo; ++v) {
      const auto [count, columns] = SumSpan(debug_.binary.ptr<std::uint8_t>(v), lo, hi);
      if (count == 0) {
        continue;
      }
      window.push_back({static_cast<float>(v),
                        static_cast<float>(columns) / static_cast<float>(count),
                        static_cast<float>(count)});
      total += count;
      column_sum += columns;
    }
    if (total >= params_.window_min_px) {
      samples.insert(samples.end(), window.begin(), window.end());
      const double next = static_cast<double>(column_sum) / static_cast<double>(total);
      momentum = next - centre;
      centre = next;
    } else {
      centre += momentum;  // carry on along the line's direction across a gap
    }
  }
}

void LaneDetector::AroundPrior(const LanePolynomial& prior, std::vector<Sample>& samples,
                               double margin_m) const {
  const int w = view_.width_px();
  const int h = view_.height_px();
  const double margin_px = margin_m * view_.column_px_per_m();
  for (int v = debug_.first_row; v < h; ++v) {
    const double u = view_.ColumnOfLeft(prior.At(view_.ForwardOfRow(v)));
    const int lo = Clamp(static_cast<int>(std::lround(u - margin_px)), 0, w);
    const int hi = Clamp(static_cast<int>(std::lround(u + margin_px)) + 1, 0, w);
    if (hi <= lo) {
      continue;
    }
    const auto [count, columns] = SumSpan(debug_.binary.ptr<std::uint8_t>(v), lo, hi);
    if (count > 0) {
      samples.push_back({static_cast<float>(v),
                         static_cast<float>(columns) / static_cast<float>(count),
                         static_cast<float>(count)});
    }
  }
}

LaneLine LaneDetector::Fit(std::vector<Sample>& samples, std::optional<double> prior_c2) const {
  LaneLine line;
  if (static_cast<int>(samples.size()) < params_.min_samples) {
    return line;
  }
  // Scratch reused from frame to frame: no allocation per fit once warm.
  std::vector<double>& x = fit_x_;
  std::vector<double>& y = fit_y_;
  std::vector<double>& wt = fit_weight_;
  std::vector<char>& keep = fit_keep_;
  x.resize(samples.size());
  y.resize(samples.size());
  wt.resize(samples.size());
  keep.assign(samples.size(), 1);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    x[i] = view_.ForwardOfRow(static_cast<double>(samples[i].row));
    y[i] = view_.LeftOfColumn(static_cast<double>(samples[i].column));
    wt[i] = static_cast<double>(samples[i].weight);
  }
  for (int pass = 0; pass < 2; ++pass) {
    double x_lo = std::numeric_limits<double>::infinity();
    double x_hi = -x_lo;
    double w_sum = 0.0;
    double x_mean = 0.0;
    int used = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (keep[i] != 0) {
        x_lo = std::min(x_lo, x[i]);
        x_hi = std::max(x_hi, x[i]);
        w_sum += wt[i];
        x_mean += wt[i] * x[i];
        ++used;
      }
    }
    if (used < params_.min_samples || x_hi - x_lo < params_.min_span_m) {
      return LaneLine{};
    }
    x_mean /= w_sum;
    const int terms = prior_c2 || x_hi - x_lo >= params_.curve_span_m ? 3 : 2;
    // Weighted least squares in x - mean, which keeps the normal equations well conditioned.
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (keep[i] == 0) {
        continue;
      }
      const double d = x[i] - x_mean;
      const Eigen::Vector3d phi(1.0, d, d * d);
      a += wt[i] * phi * phi.transpose();
      b += wt[i] * y[i] * phi;
    }
    if (prior_c2) {
      a(2, 2) += params_.curvature_prior_weight;
      b(2) += params_.curvature_prior_weight * *prior_c2;
    }
    Eigen::Vector3d k = Eigen::Vector3d::Zero();
    k.head(terms) = a.topLeftCorner(terms, terms).ldlt().solve(b.head(terms));
    double sq = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (keep[i] != 0) {
        const double d = x[i] - x_mean;
        const double r = y[i] - (k[0] + k[1] * d + k[2] * d * d);
        sq += wt[i] * r * r;
      }
    }
    const double rms = std::sqrt(sq / w_sum);
    line.found = true;
    line.samples = used;
    line.residual_m = rms;
    line.x_near_m = x_lo;
    line.x_far_m = x_hi;
    line.fit.c = {k[0] - k[1] * x_mean + k[2] * x_mean * x_mean, k[1] - 2.0 * k[2] * x_mean, k[2]};
    if (pass == 1) {
      break;
    }
    // One pass of outlier rejection: paint of the other line, or of the trailer, caught in a
    // window.
    const double limit = std::max(params_.outlier_m, 3.0 * rms);
    bool dropped = false;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (keep[i] != 0 && std::fabs(y[i] - line.fit.At(x[i])) > limit) {
        keep[i] = 0;
        dropped = true;
      }
    }
    if (!dropped) {
      break;
    }
  }
  return line;
}

LanePolynomial LaneDetector::OffsetAcross(const LaneLine& line, double offset_m) {
  // A curve parallel to a quadratic is not a quadratic shifted sideways: in a curve, shifting
  // c0 misplaces the centre by centimetres at the preview point. Offset points along the line's
  // normal and fit again.
  constexpr int kPoints = 16;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  const double x_mid = 0.5 * (line.x_near_m + line.x_far_m);
  for (int i = 0; i < kPoints; ++i) {
    const double x = line.x_near_m + (line.x_far_m - line.x_near_m) * i / (kPoints - 1);
    const double slope = line.fit.Slope(x);
    const double norm = std::sqrt(1.0 + slope * slope);
    // The left normal of the direction (1, slope) is (-slope, 1) / norm.
    const double px = x - offset_m * slope / norm - x_mid;
    const double py = line.fit.At(x) + offset_m / norm;
    const Eigen::Vector3d phi(1.0, px, px * px);
    a += phi * phi.transpose();
    b += py * phi;
  }
  const int terms = line.fit.c[2] != 0.0 ? 3 : 2;
  Eigen::Vector3d k = Eigen::Vector3d::Zero();
  k.head(terms) = a.topLeftCorner(terms, terms).ldlt().solve(b.head(terms));
  LanePolynomial out;
  out.c = {k[0] - k[1] * x_mid + k[2] * x_mid * x_mid, k[1] - 2.0 * k[2] * x_mid, k[2]};
  return out;
}

bool LaneDetector::Consistent(const LaneLine& left, const LaneLine& right) const {
  const LaneDetectorParams& p = params_;
  const double x_lo = std::min(left.x_near_m, right.x_near_m);
  const double x_hi = std::max(left.x_far_m, right.x_far_m);
  const double width_lo = left.fit.At(x_lo) - right.fit.At(x_lo);
  const double width_hi = left.fit.At(x_hi) - right.fit.At(x_hi);
  const double tolerance = p.width_tolerance * p.lane_width_m;
  return std::fabs(width_lo - p.lane_width_m) <= tolerance &&
         std::fabs(width_hi - p.lane_width_m) <= tolerance &&
         std::fabs(width_hi - width_lo) <= p.parallel_tolerance * p.lane_width_m;
}

double LaneDetector::Support(const LaneLine& line) {
  // The information a fit carries about its far end grows with the square of its span.
  const double span = line.x_far_m - line.x_near_m;
  const double noise = line.residual_m + 1e-3;
  return span * span * line.samples / (noise * noise);
}

void LaneDetector::Evaluate(double stamp_s) {
  LaneDetection& d = detection_;
  const LaneDetectorParams& p = params_;
  d.stamp_s = stamp_s;
  d.reject_reason.clear();
  for (LaneLine* line : {&d.left, &d.right}) {
    if (line->found && line->residual_m > p.max_residual_m) {
      line->found = false;
    }
  }
  bool both = d.left.found && d.right.found;
  if (both && !Consistent(d.left, d.right)) {
    // The two disagree: keep the line with more support, and say so in the confidence.
    (Support(d.left) >= Support(d.right) ? d.right : d.left).found = false;
    both = false;
  }
  double confidence = 0.0;
  double x_far = 0.0;
  if (both) {
    // Each line says where the centre is; a long, well-fitted line says it with more weight
    // than a dash glimpsed beside the trailer, whose fit is carried far to the preview point.
    const LanePolynomial from_left = OffsetAcross(d.left, -0.5 * p.lane_width_m);
    const LanePolynomial from_right = OffsetAcross(d.right, 0.5 * p.lane_width_m);
    const double wl = Support(d.left);
    const double wr = Support(d.right);
    for (std::size_t i = 0; i < 3; ++i) {
      d.centre.c[i] = (wl * from_left.c[i] + wr * from_right.c[i]) / (wl + wr);
    }
    confidence = 1.0;
    x_far = std::max(d.left.x_far_m, d.right.x_far_m);
  } else if (d.left.found || d.right.found) {
    const LaneLine& line = d.left.found ? d.left : d.right;
    d.centre = OffsetAcross(line, d.left.found ? -0.5 * p.lane_width_m : 0.5 * p.lane_width_m);
    confidence = 0.6;
    x_far = line.x_far_m;
  } else {
    d.reject_reason = "no lane line found";
  }
  if (confidence > 0.0 && std::fabs(d.centre.Curvature(p.preview_m)) > p.max_curvature_per_m) {
    d.reject_reason = "curvature beyond the track's";
    confidence = 0.0;
  }
  if (confidence > 0.0 && p.preview_m > x_far) {
    // Extrapolated to the preview point: trust falls with the distance carried.
    confidence *= std::clamp(1.0 - (p.preview_m - x_far), 0.3, 1.0);
  }
  d.valid = confidence > 0.0;
  d.confidence = confidence;
  const bool continuing = d.valid && last_valid_s_ && stamp_s - *last_valid_s_ <= p.lost_after_s;
  if (d.valid) {
    const double slope = d.centre.Slope(p.preview_m);
    const double offset = d.centre.At(p.preview_m);
    const double error = -offset * std::cos(std::atan(slope));
    const double heading = -std::atan(slope);
    const double curvature = d.centre.Curvature(p.preview_m);
    const double angle = std::atan2(offset, p.preview_m);
    const double a = continuing ? p.smoothing : 1.0;
    d.preview_error_m += a * (error - d.preview_error_m);
    d.heading_error_rad += a * (heading - d.heading_error_rad);
    d.curvature_per_m += a * (curvature - d.curvature_per_m);
    d.preview_angle_rad += a * (angle - d.preview_angle_rad);
    last_valid_s_ = stamp_s;
  }
  d.age_s = last_valid_s_ ? stamp_s - *last_valid_s_ : std::numeric_limits<double>::infinity();
  if (d.valid) {
    d.state = LaneState::kTracking;
  } else {
    d.state = last_valid_s_ && d.age_s <= p.lost_after_s ? LaneState::kSearching : LaneState::kLost;
    if (!last_valid_s_) {
      d.state = LaneState::kSearching;
    }
  }
}

}  // namespace cyclops::perception
