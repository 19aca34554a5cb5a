// The paper's figures: one panel per quantity against time, a line per truck, the leader's
// curve segments shaded red as in the paper.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "cyclops/sim/report.hpp"

namespace cyclops::sim {
namespace {

constexpr int kWidth = 1000;
constexpr int kHeight = 380;
constexpr int kLeft = 80;
constexpr int kRight = 150;  // room for the legend
constexpr int kTop = 40;
constexpr int kBottom = 50;

struct Series {
  std::string label;
  std::vector<cv::Point2d> points;  // (t, value); NaN values break the line
  cv::Scalar colour;
  bool dashed = false;
};

// A "nice" tick step for a span: 1, 2 or 5 times a power of ten, about six ticks.
double TickStep(double span) {
  const double raw = span / 6.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw) {
      return m * power;
    }
  }
  return 10.0 * power;
}

std::string Format(double v, double step) {
  char buffer[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

void Text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
}

Status Plot(const std::string& path, const std::string& title, const std::string& y_label,
            const std::vector<Series>& series, const std::vector<std::pair<double, double>>& shaded,
            double t_end, std::optional<std::pair<double, double>> y_band = std::nullopt) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Series& s : series) {
    for (const cv::Point2d& p : s.points) {
      if (std::isfinite(p.y)) {
        lo = std::min(lo, p.y);
        hi = std::max(hi, p.y);
      }
    }
  }
  if (y_band) {
    lo = std::min(lo, y_band->first);
    hi = std::max(hi, y_band->second);
  }
  if (!std::isfinite(lo)) {
    lo = 0.0;
    hi = 1.0;
  }
  if (hi - lo < 1e-6) {
    hi += 0.5;
    lo -= 0.5;
  }
  const double margin = 0.08 * (hi - lo);
  lo -= margin;
  hi += margin;
  cv::Mat img(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const double plot_w = kWidth - kLeft - kRight;
  const double plot_h = kHeight - kTop - kBottom;
  const auto to_px = [&](double t, double y) {
    return cv::Point(static_cast<int>(std::lround(kLeft + t / t_end * plot_w)),
                     static_cast<int>(std::lround(kTop + (hi - y) / (hi - lo) * plot_h)));
  };
  for (const auto& [a, b] : shaded) {
    cv::rectangle(img, to_px(a, hi), to_px(b, lo), cv::Scalar(215, 215, 255), cv::FILLED);
  }
  if (y_band) {  // the lane's edges on the lateral-error plot
    for (const double y : {y_band->first, y_band->second}) {
      cv::line(img, to_px(0.0, y), to_px(t_end, y), cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
    }
  }
  const double y_step = TickStep(hi - lo);
  for (auto k = static_cast<long>(std::ceil(lo / y_step)); static_cast<double>(k) * y_step <= hi;
       ++k) {
    const double y = static_cast<double>(k) * y_step;
    cv::line(img, to_px(0.0, y), to_px(t_end, y), cv::Scalar(230, 230, 230));
    Text(img, Format(y, y_step), to_px(0.0, y) + cv::Point(-60, 5));
  }
  const double t_step = TickStep(t_end);
  for (long k = 0; static_cast<double>(k) * t_step <= t_end + 1e-9; ++k) {
    const double t = static_cast<double>(k) * t_step;
    cv::line(img, to_px(t, lo), to_px(t, lo) + cv::Point(0, 5), cv::Scalar(30, 30, 30));
    Text(img, Format(t, t_step), to_px(t, lo) + cv::Point(-10, 22));
  }
  cv::rectangle(img, to_px(0.0, hi), to_px(t_end, lo), cv::Scalar(30, 30, 30));
  Text(img, title, {kLeft, kTop - 14}, 0.6);
  Text(img, "time (s)", {kLeft + static_cast<int>(plot_w / 2) - 30, kHeight - 10});
  Text(img, y_label, {8, kTop - 14});
  int legend_y = kTop + 10;
  for (const Series& s : series) {
    std::optional<cv::Point> last;
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      const cv::Point2d& p = s.points[k];
      if (!std::isfinite(p.y)) {
        last.reset();
        continue;
      }
      const cv::Point px = to_px(p.x, std::clamp(p.y, lo, hi));
      if (last && (!s.dashed || (k / 4) % 2 == 0)) {
        cv::line(img, *last, px, s.colour, 2, cv::LINE_AA);
      }
      last = px;
    }
    const int x0 = kWidth - kRight + 12;
    for (int x = x0; x < x0 + 28; x += s.dashed ? 8 : 28) {
      cv::line(img, {x, legend_y}, {std::min(x + (s.dashed ? 4 : 28), x0 + 28), legend_y}, s.colour,
               2, cv::LINE_AA);
    }
    Text(img, s.label, {x0 + 34, legend_y + 5});
    legend_y += 20;
  }
  if (!cv::imwrite(path, img)) {
    return Status(StatusCode::kUnavailable, path + ": cannot write the figure");
  }
  return Status::Ok();
}

const std::array<cv::Scalar, 6> kColours = {cv::Scalar(40, 40, 200),  cv::Scalar(40, 150, 40),
                                            cv::Scalar(200, 90, 30),  cv::Scalar(150, 40, 150),
                                            cv::Scalar(30, 150, 200), cv::Scalar(100, 100, 100)};

std::vector<cv::Point2d> Column(const std::vector<Sample>& samples,
                                const std::function<double(const Sample&)>& get) {
  std::vector<cv::Point2d> out;
  out.reserve(samples.size());
  for (const Sample& s : samples) {
    out.emplace_back(s.t_s, get(s));
  }
  return out;
}

}  // namespace

Status WriteFigures(const RunRecord& record, const std::string& dir) {
  for (const CameraSnapshot& shot : record.snapshots) {
    char name[96];
    std::snprintf(name, sizeof name, "/camera_%s_%07.3fs.png", shot.truck.c_str(), shot.t_s);
    const cv::Mat frame(shot.height_px, shot.width_px, CV_8UC1,
                        const_cast<std::uint8_t*>(shot.pixels.data()));  // NOLINT: read only
    if (!cv::imwrite(dir + name, frame)) {
      return Status(StatusCode::kUnavailable, dir + name + ": cannot write the snapshot");
    }
  }
  const double t_end = std::max(record.sim_time_s, 1e-3);
  std::vector<Series> speed;
  std::vector<Series> gap;
  std::vector<Series> lateral;
  for (std::size_t i = 0; i < record.trucks.size(); ++i) {
    const cv::Scalar& colour = kColours[i % kColours.size()];
    const std::string& name = record.trucks[i].name;
    const auto& samples = record.samples[i];
    speed.push_back({name, Column(samples, [](const Sample& s) { return s.speed_mps; }), colour});
    if (i == 0) {
      speed.push_back({name + " ref",
                       Column(samples, [](const Sample& s) { return s.speed_ref_mps; }), colour,
                       true});
    } else {
      gap.push_back({name, Column(samples, [](const Sample& s) { return s.gap_m; }), colour});
      gap.push_back({name + " ref", Column(samples, [](const Sample& s) { return s.gap_ref_m; }),
                     colour, true});
    }
    lateral.push_back(
        {name, Column(samples, [](const Sample& s) { return s.lateral_error_m; }), colour});
  }
  const auto& curves = record.leader_curve_intervals_s;
  if (Status s = Plot(dir + "/speed.png", record.scenario + ": speed", "m/s", speed, curves, t_end);
      !s.ok()) {
    return s;
  }
  if (!gap.empty()) {
    if (Status s = Plot(dir + "/gap.png", record.scenario + ": gap", "m", gap, curves, t_end);
        !s.ok()) {
      return s;
    }
  }
  return Plot(dir + "/lateral_error.png", record.scenario + ": lateral error (lane edges grey)",
              "m", lateral, curves, t_end, std::make_pair(-0.175, 0.175));
}

}  // namespace cyclops::sim
