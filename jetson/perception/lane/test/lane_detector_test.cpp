#include "cyclops/perception/lane_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "cyclops/perception/lane_overlay.hpp"
#include "sim_scene.hpp"

namespace cyclops::perception {
namespace {

using testing::SimScene;
using testing::Truth;

constexpr double kDeg = std::numbers::pi / 180.0;

struct Errors {
  double lateral_sq = 0.0;
  double heading_sq = 0.0;
  int n = 0;
  int invalid = 0;
  void Add(const LaneDetection& d, const Truth& t) {
    if (!d.valid) {
      ++invalid;
      return;
    }
    lateral_sq += std::pow(d.preview_error_m - t.preview_error_m, 2);
    heading_sq += std::pow(d.heading_error_rad - t.heading_error_rad, 2);
    ++n;
  }
  double lateral_rms_m() const {
    return n > 0 ? std::sqrt(lateral_sq / n) : std::numeric_limits<double>::infinity();
  }
  double heading_rms_deg() const {
    return n > 0 ? std::sqrt(heading_sq / n) / kDeg : std::numeric_limits<double>::infinity();
  }
};

// With CYCLOPS_LANE_DEBUG_DIR set, frames the test names are written there with overlays.
void MaybeSave(const LaneDetector& detector, const cv::Mat& frame, const std::string& name) {
  if (const char* dir = std::getenv("CYCLOPS_LANE_DEBUG_DIR")) {
    cv::imwrite(std::string(dir) + "/" + name + ".png", DrawLaneOverlay(detector, frame));
  }
}

// The view's maps are built once per camera and shared by every detector made from them.
LaneDetector MakeDetector(const SimScene& scene, LaneDetectorParams params = {}) {
  static std::map<const SimScene*, BirdsEyeView> views;
  auto found = views.find(&scene);
  if (found == views.end()) {
    auto bev = BirdsEyeView::Create(scene.calibration());
    EXPECT_TRUE(bev.ok()) << bev.status().message();
    found = views.emplace(&scene, std::move(bev).value()).first;
  }
  return LaneDetector(found->second, params);
}

// Poses round the whole lap (straights and curves), off centre and turned.
TEST(LaneDetector, PreviewErrorAndHeadingMatchGroundTruthRoundTheLap) {
  SimScene scene;
  Errors errors;
  for (int k = 0; k < 16; ++k) {
    const double s = scene.lap_m() * (k + 0.3) / 16.0;
    for (const auto& [offset, yaw] :
         {std::pair{0.0, 0.0}, std::pair{0.04, -3.0 * kDeg}, std::pair{-0.04, 3.0 * kDeg}}) {
      LaneDetector detector = MakeDetector(scene);
      const Pose2 truck = scene.TruckAt(s, offset, yaw);
      const LaneDetection& d = detector.Process(scene.Render(truck), 0.0, std::nullopt);
      MaybeSave(detector, scene.Render(truck),
                "lap_" + std::to_string(k) + "_" + std::to_string(static_cast<int>(offset * 100)));
      EXPECT_TRUE(d.valid) << "s " << s << ": " << d.reject_reason;
      EXPECT_TRUE(d.left.found && d.right.found) << "s " << s;
      errors.Add(d, scene.TruthAt(truck, detector.params().preview_m));
    }
  }
  std::printf("lap: %d frames, lateral RMS %.2f mm, heading RMS %.3f deg\n", errors.n,
              errors.lateral_rms_m() * 1e3, errors.heading_rms_deg());
  EXPECT_EQ(errors.invalid, 0);
  EXPECT_LT(errors.lateral_rms_m(), 0.01);
  EXPECT_LT(errors.heading_rms_deg(), 1.0);
}

// The figure: gaps 0.3-1.5 m, with the trailer seen by a perfect lidar, driving at
// 1 m/s from the straight into the curve (15 frames a second; the first 0.2 s settle the
// filter and are not scored).
TEST(LaneDetector, StaysAccurateBehindATrailerWithTheDynamicRoi) {
  SimScene scene;
  std::printf("gap_m  valid  lateral_rms_mm  heading_rms_deg\n");
  for (const double gap : {0.3, 0.4, 0.6, 0.8, 1.0, 1.5}) {
    Errors errors;
    LaneDetector detector = MakeDetector(scene);
    for (int f = 0; f < 40; ++f) {
      const double t = f / 15.0;
      const double s = 5.8 + t;
      const Pose2 truck = scene.TruckAt(s, 0.02 * std::cos(t), -1.0 * kDeg * std::sin(t));
      const cv::Mat& frame = scene.Render(truck, scene.TrailerAhead(s, gap));
      const LaneDetection& d = detector.Process(frame, t, scene.FaceSeenFrom(truck, s, gap));
      if (f % 8 == 0) {
        MaybeSave(detector, frame,
                  "gap_" + std::to_string(static_cast<int>(gap * 10)) + "_" + std::to_string(f));
      }
      if (t >= 0.2) {
        errors.Add(d, scene.TruthAt(truck, detector.params().preview_m));
      }
    }
    std::printf("%.1f    %d/%d    %.2f           %.3f\n", gap, errors.n, errors.n + errors.invalid,
                errors.lateral_rms_m() * 1e3, errors.heading_rms_deg());
    EXPECT_EQ(errors.invalid, 0) << "gap " << gap;
    if (gap >= 0.6) {
      EXPECT_LT(errors.lateral_rms_m(), 0.01) << "gap " << gap;
      EXPECT_LT(errors.heading_rms_deg(), 1.0) << "gap " << gap;
    } else {
      // Closer, the trailer hides the lines beyond about 0.8 m: the preview point, 1.34 m
      // ahead, is extrapolated, and entering the curve its curvature is not yet seen.
      EXPECT_LT(errors.lateral_rms_m(), 0.025) << "gap " << gap;
      EXPECT_LT(errors.heading_rms_deg(), 5.0) << "gap " << gap;
    }
  }
}

// At 0.4 m the trailer's smeared body covers the view's far rows: without the dynamic ROI
// the detector is fooled or gives up.
TEST(LaneDetector, TheDynamicRoiKeepsDetectionWhereTheStaticRoiFails) {
  SimScene scene;
  const double gap = 0.4;
  Errors by_mode[3];
  const RoiMode modes[3] = {RoiMode::kStatic, RoiMode::kRows, RoiMode::kWedge};
  for (int m = 0; m < 3; ++m) {
    LaneDetectorParams params;
    params.roi_mode = modes[m];
    for (int k = 0; k < 8; ++k) {
      const double s = scene.lap_m() * (k + 0.1) / 8.0;
      LaneDetector detector = MakeDetector(scene, params);
      const Pose2 truck = scene.TruckAt(s, 0.0, 0.0);
      const LaneDetection& d = detector.Process(scene.Render(truck, scene.TrailerAhead(s, gap)),
                                                0.0, scene.FaceSeenFrom(truck, s, gap));
      const Truth t = scene.TruthAt(truck, params.preview_m);
      // A detection more than 3 cm off is as good as none.
      if (d.valid && std::fabs(d.preview_error_m - t.preview_error_m) > 0.03) {
        ++by_mode[m].invalid;
      } else {
        by_mode[m].Add(d, t);
      }
    }
  }
  std::printf("gap 0.4 m, good detections of 8: static %d, rows %d, wedge %d\n", by_mode[0].n,
              by_mode[1].n, by_mode[2].n);
  EXPECT_GE(by_mode[0].invalid, 4) << "the static ROI should fail behind a close trailer";
  EXPECT_EQ(by_mode[2].invalid, 0);
  // One frame, no history: the fit behind a close trailer is carried far (see above).
  EXPECT_LT(by_mode[2].lateral_rms_m(), 0.02);
}

TEST(LaneDetector, FollowsALapFrameByFrameUsingThePriorFit) {
  SimScene scene;
  LaneDetector detector = MakeDetector(scene);
  Errors errors;
  int from_prior = 0;
  // 1 m/s at 30 Hz over a straight into the curve, weaving a little.
  for (int f = 0; f < 45; ++f) {
    const double t = f / 30.0;
    const double s = 6.0 + t;
    const Pose2 truck = scene.TruckAt(s, 0.03 * std::sin(2.0 * t), 2.0 * kDeg * std::cos(2.0 * t));
    const LaneDetection& d = detector.Process(scene.Render(truck), t, std::nullopt);
    errors.Add(d, scene.TruthAt(truck, detector.params().preview_m));
    from_prior += detector.debug().from_prior ? 1 : 0;
  }
  EXPECT_EQ(errors.invalid, 0);
  EXPECT_GE(from_prior, 40);
  // The filter lags a weaving truck a little; still well inside the centimetre.
  EXPECT_LT(errors.lateral_rms_m(), 0.01);
  EXPECT_LT(errors.heading_rms_deg(), 1.0);
}

TEST(LaneDetector, ABlackFrameIsALostLaneNotTheOldFit) {
  SimScene scene;
  LaneDetector detector = MakeDetector(scene);
  const Pose2 truck = scene.TruckAt(3.0, 0.0, 0.0);
  ASSERT_TRUE(detector.Process(scene.Render(truck), 0.0, std::nullopt).valid);
  const cv::Mat black = cv::Mat::zeros(480, 640, CV_8UC1);
  const LaneDetection& first = detector.Process(black, 0.033, std::nullopt);
  EXPECT_FALSE(first.valid);
  EXPECT_EQ(first.state, LaneState::kSearching);
  EXPECT_FALSE(first.reject_reason.empty());
  double t = 0.033;
  while (t < 0.5) {
    t += 0.033;
    detector.Process(black, t, std::nullopt);
  }
  EXPECT_EQ(detector.last().state, LaneState::kLost);
  EXPECT_GT(detector.last().age_s, 0.25);
  // And it comes back.
  EXPECT_TRUE(detector.Process(scene.Render(truck), t + 0.033, std::nullopt).valid);
}

TEST(LaneDetector, CopesWithExposureAndNoise) {
  for (const auto& [exposure, noise] : {std::pair{0.55, 4.0}, std::pair{1.5, 4.0}}) {
    sim::CameraConfig camera;
    camera.exposure = exposure;
    camera.noise_dn = noise;
    SimScene scene(camera);
    Errors errors;
    for (int k = 0; k < 6; ++k) {
      const double s = scene.lap_m() * (k + 0.2) / 6.0;
      LaneDetector detector = MakeDetector(scene);
      const Pose2 truck = scene.TruckAt(s, -0.02, 1.0 * kDeg);
      errors.Add(detector.Process(scene.Render(truck), 0.0, std::nullopt),
                 scene.TruthAt(truck, detector.params().preview_m));
    }
    EXPECT_EQ(errors.invalid, 0) << "exposure " << exposure;
    EXPECT_LT(errors.lateral_rms_m(), 0.01) << "exposure " << exposure;
  }
}

}  // namespace
}  // namespace cyclops::perception
