#include "cyclops/perception/lane_overlay.hpp"

#include <opencv2/imgproc.hpp>
#include <string>

namespace cyclops::perception {
namespace {

const cv::Scalar kLeft(255, 128, 0);
const cv::Scalar kRight(0, 220, 255);
const cv::Scalar kCentre(255, 0, 255);
const cv::Scalar kWindow(0, 200, 0);
const cv::Scalar kMask(0, 0, 200);

// A fitted line over its span, as points in the view (view = true) or the camera frame.
std::vector<cv::Point> Trace(const BirdsEyeView& bev, const LanePolynomial& fit, double x0,
                             double x1, bool in_view) {
  std::vector<cv::Point> points;
  constexpr int kSteps = 40;
  for (int i = 0; i <= kSteps; ++i) {
    const double x = x0 + (x1 - x0) * i / kSteps;
    const double y = fit.At(x);
    if (in_view) {
      points.emplace_back(static_cast<int>(std::lround(bev.ColumnOfLeft(y))),
                          static_cast<int>(std::lround(bev.RowOfForward(x))));
    } else if (const auto p = bev.FloorToImage(x, y)) {
      points.emplace_back(static_cast<int>(std::lround(p->x)), static_cast<int>(std::lround(p->y)));
    }
  }
  return points;
}

}  // namespace

LaneOverlayInput CaptureLaneOverlay(const LaneDetector& detector, const cv::Mat& frame) {
  LaneOverlayInput in;
  in.frame = frame.clone();
  in.debug = detector.debug();
  // The detector draws its next frame's images into the same pixels.
  in.debug.view = detector.debug().view.clone();
  in.debug.binary = detector.debug().binary.clone();
  in.detection = detector.last();
  return in;
}

cv::Mat DrawLaneOverlay(const LaneDetector& detector, const cv::Mat& frame) {
  LaneOverlayInput in;
  in.frame = frame;  // drawn at once: no copies needed
  in.debug = detector.debug();
  in.detection = detector.last();
  return DrawLaneOverlay(detector.view(), in);
}

cv::Mat DrawLaneOverlay(const BirdsEyeView& bev, const LaneOverlayInput& input) {
  const cv::Mat& frame = input.frame;
  const LaneDebug& dbg = input.debug;
  const LaneDetection& d = input.detection;
  const BirdsEyeCalibration& cal = bev.calibration();

  cv::Mat camera;
  if (frame.channels() == 1) {
    cv::cvtColor(frame, camera, cv::COLOR_GRAY2BGR);
  } else {
    camera = frame.clone();
  }
  // The bird's-eye area's outline, traced along its four edges.
  std::vector<cv::Point> outline;
  const double xs[] = {cal.near_m, cal.far_m};
  for (int edge = 0; edge < 4; ++edge) {
    for (int i = 0; i <= 20; ++i) {
      const double t = i / 20.0;
      double x = 0.0;
      double y = 0.0;
      switch (edge) {
        case 0:
          x = xs[0];
          y = cal.half_width_m * (1 - 2 * t);
          break;
        case 1:
          x = xs[0] + (xs[1] - xs[0]) * t;
          y = -cal.half_width_m;
          break;
        case 2:
          x = xs[1];
          y = -cal.half_width_m * (1 - 2 * t);
          break;
        default:
          x = xs[1] - (xs[1] - xs[0]) * t;
          y = cal.half_width_m;
          break;
      }
      if (const auto p = bev.FloorToImage(x, y)) {
        outline.emplace_back(static_cast<int>(std::lround(p->x)),
                             static_cast<int>(std::lround(p->y)));
      }
    }
  }
  if (outline.size() > 2) {
    cv::polylines(camera, outline, true, cv::Scalar(0, 160, 255), 1);
  }

  cv::Mat top;
  cv::cvtColor(dbg.view, top, cv::COLOR_GRAY2BGR);
  for (int v = 0; v < top.rows; ++v) {
    const std::uint8_t* b = dbg.binary.ptr<std::uint8_t>(v);
    auto* px = top.ptr<cv::Vec3b>(v);
    for (int u = 0; u < top.cols; ++u) {
      if (b[u] != 0) {
        px[u] = cv::Vec3b(255, 255, 255);
      }
    }
    const auto& m = dbg.masked[static_cast<std::size_t>(v)];
    const int lo = v < dbg.first_row ? 0 : m[0];
    const int hi = v < dbg.first_row ? top.cols : m[1];
    for (int u = lo; u < hi; ++u) {
      px[u] = px[u] / 2 + cv::Vec3b(0, 0, 120);
    }
  }
  for (const cv::Rect& w : dbg.windows) {
    cv::rectangle(top, w, kWindow, 1);
  }
  for (const auto& s : dbg.left_samples_px) {
    cv::circle(top, s, 1, kLeft, -1);
  }
  for (const auto& s : dbg.right_samples_px) {
    cv::circle(top, s, 1, kRight, -1);
  }
  struct Drawn {
    const LaneLine* line;
    cv::Scalar colour;
  };
  for (const Drawn& l : {Drawn{&d.left, kLeft}, Drawn{&d.right, kRight}}) {
    if (l.line->found) {
      cv::polylines(top, Trace(bev, l.line->fit, l.line->x_near_m, l.line->x_far_m, true), false,
                    l.colour, 2);
      cv::polylines(camera, Trace(bev, l.line->fit, l.line->x_near_m, l.line->x_far_m, false),
                    false, l.colour, 2);
    }
  }
  if (d.valid) {
    cv::polylines(top, Trace(bev, d.centre, cal.near_m, cal.far_m, true), false, kCentre, 1);
    cv::polylines(camera, Trace(bev, d.centre, cal.near_m, cal.far_m, false), false, kCentre, 1);
  }
  // Side by side at the camera frame's height.
  const double scale = static_cast<double>(camera.rows) / top.rows;
  cv::Mat top_scaled;
  cv::resize(top, top_scaled, {}, scale, scale, cv::INTER_NEAREST);
  cv::Mat out(camera.rows, camera.cols + top_scaled.cols, CV_8UC3);
  camera.copyTo(out(cv::Rect(0, 0, camera.cols, camera.rows)));
  top_scaled.copyTo(out(cv::Rect(camera.cols, 0, top_scaled.cols, top_scaled.rows)));
  if (top_scaled.rows < out.rows) {  // rounding: the rest of the view's column black
    out(cv::Rect(camera.cols, top_scaled.rows, top_scaled.cols, out.rows - top_scaled.rows))
        .setTo(cv::Scalar::all(0));
  }
  const std::string text = std::string(ToString(d.state)) +
                           (d.valid ? "" : " (" + d.reject_reason + ")") + "  eL " +
                           std::to_string(d.preview_error_m * 100.0).substr(0, 5) + " cm  conf " +
                           std::to_string(d.confidence).substr(0, 4);
  cv::putText(out, text, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 255, 0), 1);
  return out;
}

}  // namespace cyclops::perception
