#include "lane_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cyclops/perception/lane_detector.hpp"
#include "cyclops/perception/lane_overlay.hpp"
#include "image_paths.hpp"

namespace cyclops::tools {
namespace {

namespace fs = std::filesystem;
using perception::BirdsEyeView;

// The bird's-eye view with lines every `step_m` of floor, labelled in metres: straight,
// evenly spaced lane lines between them say the calibration is right.
cv::Mat GridView(const BirdsEyeView& bev, const cv::Mat& view, double step_m) {
  cv::Mat out;
  cv::cvtColor(view, out, cv::COLOR_GRAY2BGR);
  const auto& c = bev.calibration();
  const cv::Scalar colour(0, 200, 255);
  const auto first_x = static_cast<long>(std::ceil(c.near_m / step_m));
  const auto last_x = static_cast<long>(std::floor(c.far_m / step_m));
  for (long k = first_x; k <= last_x; ++k) {
    const double x = static_cast<double>(k) * step_m;
    const int v = static_cast<int>(std::lround(bev.RowOfForward(x)));
    cv::line(out, {0, v}, {out.cols - 1, v}, colour, 1);
    char label[32];
    std::snprintf(label, sizeof label, "%.2f", x);
    cv::putText(out, label, {2, v - 2}, cv::FONT_HERSHEY_PLAIN, 0.8, colour, 1);
  }
  const auto half = static_cast<long>(std::floor(c.half_width_m / step_m));
  for (long k = -half; k <= half; ++k) {
    const int u = static_cast<int>(std::lround(bev.ColumnOfLeft(static_cast<double>(k) * step_m)));
    cv::line(out, {u, 0}, {u, out.rows - 1}, colour, 1);
  }
  return out;
}

}  // namespace

void AddLaneCommand(CLI::App& app, LaneOptions& o) {
  auto* lane = app.add_subcommand(
      "lane", "Run the lane detector of a bird's-eye calibration on photos; write overlays");
  lane->add_option("--calibration", o.calibration,
                   "Bird's-eye calibration (camera, mount or homography, view, lane)")
      ->required()
      ->check(CLI::ExistingFile);
  lane->add_option("--images", o.images,
                   "Directories, image files or glob patterns; resized to the calibration's size")
      ->required()
      ->expected(1, -1);
  lane->add_option("--out", o.out, "Directory for <photo>_lane.png and <photo>_birds_eye.png")
      ->required();
  lane->add_option("--grid-m", o.grid_m, "Grid spacing on the bird's-eye view, m (0: auto)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

int LaneCommand(const LaneOptions& o) {
  std::vector<std::string> paths;
  if (!ExpandImagePaths(o.images, paths)) {
    return 2;
  }
  const Result<ConfigNode> root = ConfigNode::Load(o.calibration);
  if (!root.ok()) {
    std::fprintf(stderr, "cyclops-calibrate: %s\n", root.status().message().c_str());
    return 1;
  }
  const Result<perception::BirdsEyeCalibration> calibration =
      perception::ParseBirdsEyeCalibration(*root);
  if (!calibration.ok()) {
    std::fprintf(stderr, "cyclops-calibrate: %s\n", calibration.status().message().c_str());
    return 1;
  }
  perception::LaneDetectorParams params;
  if (root->node()["lane"]) {
    const Result<perception::LaneDetectorParams> parsed =
        perception::ParseLaneDetectorParams(root->Child("lane"));
    if (!parsed.ok()) {
      std::fprintf(stderr, "cyclops-calibrate: %s\n", parsed.status().message().c_str());
      return 1;
    }
    params = *parsed;
  }
  Result<BirdsEyeView> bev = BirdsEyeView::Create(*calibration);
  if (!bev.ok()) {
    std::fprintf(stderr, "cyclops-calibrate: %s: %s\n", o.calibration.c_str(),
                 bev.status().message().c_str());
    return 1;
  }
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) {
    std::fprintf(stderr, "cyclops-calibrate: %s: %s\n", o.out.c_str(), ec.message().c_str());
    return 1;
  }
  // Auto: a 1-2-5 step giving about four lines across the narrower side of the view.
  const double side_m =
      std::min(calibration->far_m - calibration->near_m, 2.0 * calibration->half_width_m) / 4.0;
  const double decade = std::pow(10.0, std::floor(std::log10(side_m)));
  const double mantissa = side_m / decade;
  const double nice = mantissa < 1.5 ? 1.0 : mantissa < 3.5 ? 2.0 : mantissa < 7.5 ? 5.0 : 10.0;
  const double step_m = o.grid_m > 0.0 ? o.grid_m : nice * decade;
  const cv::Size size(calibration->intrinsics.width_px, calibration->intrinsics.height_px);
  int found = 0;
  for (const std::string& path : paths) {
    const cv::Mat raw = cv::imread(path, cv::IMREAD_COLOR);
    if (raw.empty()) {
      std::fprintf(stderr, "cyclops-calibrate: %s: not a readable image\n", path.c_str());
      return 1;
    }
    cv::Mat frame = raw;
    if (raw.size() != size) {
      cv::resize(raw, frame, size, 0, 0, cv::INTER_AREA);
    }
    perception::LaneDetector detector(*bev, params);
    const perception::LaneDetection& d = detector.Process(frame, 0.0, std::nullopt);
    const double x = calibration->near_m;
    std::printf("%s: %s", path.c_str(), d.valid ? "lane" : "no lane");
    if (d.valid) {
      std::printf(" (left %s, right %s), centre %.3f m at %.2f m ahead, confidence %.2f",
                  d.left.found ? "found" : "missing", d.right.found ? "found" : "missing",
                  d.centre.At(x), x, d.confidence);
      if (d.left.found && d.right.found) {
        std::printf(", width %.3f m", d.left.fit.At(x) - d.right.fit.At(x));
      }
      ++found;
    } else {
      std::printf(": %s", d.reject_reason.c_str());
    }
    std::printf("\n");
    const std::string stem = (fs::path(o.out) / fs::path(path).stem()).string();
    if (!cv::imwrite(stem + "_lane.png", perception::DrawLaneOverlay(detector, frame)) ||
        !cv::imwrite(stem + "_birds_eye.png", GridView(*bev, detector.debug().view, step_m))) {
      std::fprintf(stderr, "cyclops-calibrate: cannot write %s_*.png\n", stem.c_str());
      return 1;
    }
  }
  std::printf("lane found on %d of %zu photos; overlays in %s\n", found, paths.size(),
              o.out.c_str());
  return 0;
}

}  // namespace cyclops::tools
