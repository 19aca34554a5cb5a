// Calibration and detector parameters from YAML, with errors that name the file and key.

#include <cmath>
#include <numbers>

#include "cyclops/common/camera_config.hpp"
#include "cyclops/perception/birds_eye.hpp"
#include "cyclops/perception/lane_detector.hpp"

namespace cyclops::perception {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

// A [a, b] pair of numbers.
std::optional<cv::Point2d> ReadPair(const ConfigNode& node) {
  const YAML::Node& n = node.node();
  if (!n.IsSequence() || n.size() != 2) {
    return std::nullopt;
  }
  try {
    return cv::Point2d(n[0].as<double>(), n[1].as<double>());
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

std::array<cv::Point2d, 4> ReadQuad(ConfigReader& r, const std::string& key) {
  std::array<cv::Point2d, 4> out{};
  const std::vector<ConfigNode> points = r.Sequence(key, true);
  if (r.ok() && points.size() != 4) {
    r.Fail(key, "expected 4 points");
    return out;
  }
  for (std::size_t i = 0; i < points.size() && i < 4; ++i) {
    const auto p = ReadPair(points[i]);
    if (!p) {
      r.Fail(key, "point " + std::to_string(i) + " is not a pair of numbers");
      return out;
    }
    out[i] = *p;
  }
  return out;
}

}  // namespace

Result<BirdsEyeCalibration> ParseBirdsEyeCalibration(const ConfigNode& root) {
  ConfigReader r(root);
  BirdsEyeCalibration c;
  if (const auto camera = r.Child("camera", true)) {
    Result<CameraIntrinsics> in = ParseCameraIntrinsics(*camera);
    if (in.ok()) {
      c.intrinsics = *in;
    } else {
      r.Absorb(in.status());
    }
  }
  // The pose is needed for kMount and, for the dynamic ROI's wedge, in both.
  if (const auto mount = r.Child("mount", false)) {
    ConfigReader m(*mount);
    c.pose.forward_m = m.NumberOr("forward_m", c.pose.forward_m, -5.0, 50.0);
    c.pose.left_m = m.NumberOr("left_m", c.pose.left_m, -5.0, 5.0);
    c.pose.height_m = m.NumberOr("height_m", c.pose.height_m, 0.01, 10.0);
    c.pose.pitch_down_rad = m.NumberOr("pitch_down_deg", 0.0, -90.0, 90.0) * kRadPerDeg;
    c.pose.yaw_rad = m.NumberOr("yaw_deg", 0.0, -180.0, 180.0) * kRadPerDeg;
    c.pose.roll_rad = m.NumberOr("roll_deg", 0.0, -180.0, 180.0) * kRadPerDeg;
    r.Absorb(m.Finish());
  }
  if (const auto warp = r.Child("homography", false)) {
    ConfigReader h(*warp);
    HomographyWarp w;
    w.image_px = ReadQuad(h, "image_px");
    w.floor_m = ReadQuad(h, "floor_m");
    r.Absorb(h.Finish());
    c.warp = w;
    c.kind = BirdsEyeCalibration::Kind::kHomography;
  } else if (!r.Has("mount")) {
    r.Fail("mount", "either mount (the camera's pose) or homography is required");
  }
  if (const auto view = r.Child("view", true)) {
    ConfigReader v(*view);
    c.near_m = v.Number("near_m", -10.0, 100.0);
    c.far_m = v.Number("far_m", -10.0, 200.0);
    c.half_width_m = v.Number("half_width_m", 0.01, 50.0);
    const double scale = v.NumberOr("px_per_m", 0.0, 0.0, 5000.0);
    c.px_per_m_forward = v.NumberOr("px_per_m_forward", scale, 0.1, 5000.0);
    c.px_per_m_lateral = v.NumberOr("px_per_m_lateral", scale, 0.1, 5000.0);
    if (v.ok() && (c.px_per_m_forward <= 0.0 || c.px_per_m_lateral <= 0.0)) {
      v.Fail("px_per_m", "required (or px_per_m_forward and px_per_m_lateral)");
    }
    r.Absorb(v.Finish());
  }
  (void)r.Child("lane", false);  // the detector's parameters, read by ParseLaneDetectorParams
  if (Status s = r.Finish(); !s.ok()) {
    return s;
  }
  if (Status s = c.Validate(); !s.ok()) {
    return Status(s.code(), root.file() + ": " + s.message());
  }
  return c;
}

Result<LaneDetectorParams> ParseLaneDetectorParams(const ConfigNode& node,
                                                   const LaneDetectorParams& defaults) {
  ConfigReader r(node);
  LaneDetectorParams p = defaults;
  ReadParams(r, LaneDetectorParamTable(), p);
  if (r.Has("colour_weights_bgr")) {
    const std::vector<ConfigNode> k = r.Sequence("colour_weights_bgr", true);
    if (k.size() != 3) {
      r.Fail("colour_weights_bgr", "expected 3 weights (blue, green, red)");
    }
    for (std::size_t i = 0; i < k.size() && i < 3; ++i) {
      try {
        p.colour_weights_bgr[i] = k[i].node().as<double>();
      } catch (const YAML::Exception&) {
        r.Fail("colour_weights_bgr", "element " + std::to_string(i) + " is not a number");
      }
    }
  }
  if (const auto b = r.OptionalString("binarisation")) {
    if (*b == "global") {
      p.binarisation = Binarisation::kGlobal;
    } else if (*b == "adaptive") {
      p.binarisation = Binarisation::kAdaptive;
    } else {
      r.Fail("binarisation", "'" + *b + "' is not global or adaptive");
    }
  }
  if (const auto m = r.OptionalString("roi_mode")) {
    if (const Result<RoiMode> mode = ParseRoiMode(*m); mode.ok()) {
      p.roi_mode = *mode;
    } else {
      r.Fail("roi_mode", mode.status().message());
    }
  }
  CheckRelations(r, LaneDetectorParamTable(), p);
  if (Status s = r.Finish(); !s.ok()) {
    return s;
  }
  return p;
}

}  // namespace cyclops::perception
