#include "cyclops/perception/baseline_lane_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "cyclops/interfaces/truck_geometry.hpp"
#include "sim_scene.hpp"

namespace cyclops::perception {
namespace {

using testing::SimScene;

// The original's preview row, 1.04 m ahead of the lidar.
constexpr double kPreviewM = 1.34;
// Poses on the oval's first straight, at different phases of the dashed divider.
constexpr double kStraightS[] = {1.0, 2.0, 3.0, 4.0};

// Every scene here has the default camera: its view's maps are built once.
BaselineLaneDetector MakeDetector(const SimScene& scene, bool row_cut_roi) {
  static const BirdsEyeView view = [&] {
    auto created = BirdsEyeView::Create(scene.calibration());
    EXPECT_TRUE(created.ok()) << created.status().message();
    return std::move(created).value();
  }();
  return BaselineLaneDetector(view, kPreviewM, row_cut_roi, TruckGeometry{}.lidar_forward_m);
}

TEST(BaselineLaneDetector, FindsBothLinesOfAStraightLane) {
  SimScene scene;
  BaselineLaneDetector detector = MakeDetector(scene, false);
  EXPECT_FALSE(detector.last().valid);
  for (const double s : kStraightS) {
    const Pose2 truck = scene.TruckAt(s, 0.0, 0.0);
    const LaneDetection& d = detector.Process(scene.Render(truck), s, std::nullopt);
    ASSERT_TRUE(d.valid) << "s " << s;
    EXPECT_TRUE(d.left.found && d.right.found) << "s " << s;
    EXPECT_DOUBLE_EQ(d.confidence, 1.0);
    EXPECT_NEAR(d.left.fit.At(kPreviewM) - d.right.fit.At(kPreviewM), 0.35, 0.02) << "s " << s;
    EXPECT_NEAR(d.preview_error_m, scene.TruthAt(truck, kPreviewM).preview_error_m, 0.01)
        << "s " << s;
  }
}

TEST(BaselineLaneDetector, MeasuresAnOffsetTruckWithItsSign) {
  SimScene scene;
  for (const double offset_m : {0.04, -0.04}) {
    for (const double s : kStraightS) {
      BaselineLaneDetector detector = MakeDetector(scene, false);
      const Pose2 truck = scene.TruckAt(s, offset_m, 0.0);
      const LaneDetection& d = detector.Process(scene.Render(truck), 0.0, std::nullopt);
      ASSERT_TRUE(d.valid);
      // Left of the centre path is a positive error.
      EXPECT_NEAR(d.preview_error_m, offset_m, 0.01) << "s " << s;
      EXPECT_NEAR(d.preview_error_m, scene.TruthAt(truck, kPreviewM).preview_error_m, 0.01);
    }
  }
}

// The paper's failure: 0.6 m behind a white trailer, the static ROI lets the trailer's body
// into the far windows, which pull both lines towards it; cutting the rows beyond its face keeps
// the windows on the paint.
TEST(BaselineLaneDetector, ATrailerPullsTheStaticRoisLinesButNotTheRowCuts) {
  SimScene scene;
  const double gap_m = 0.6;
  for (const double offset_m : {0.0, 0.03}) {
    for (const double s : kStraightS) {
      const Pose2 truck = scene.TruckAt(s, offset_m, 0.0);
      const cv::Mat& frame = scene.Render(truck, scene.TrailerAhead(s, gap_m));
      const Occluder face = scene.FaceSeenFrom(truck, s, gap_m);
      const double truth_m = scene.TruthAt(truck, kPreviewM).preview_error_m;
      // Square to the straight, the lines lie half a lane either side of the centre path.
      const auto worst_line_m = [&](const LaneDetection& d) {
        return std::max(std::fabs(d.left.fit.At(kPreviewM) - (0.175 - truth_m)),
                        std::fabs(d.right.fit.At(kPreviewM) - (-0.175 - truth_m)));
      };
      BaselineLaneDetector static_roi = MakeDetector(scene, false);
      const LaneDetection& fooled = static_roi.Process(frame, 0.0, face);
      ASSERT_TRUE(fooled.valid);  // the original never says it is lost
      EXPECT_GT(worst_line_m(fooled), 0.03) << "s " << s;

      BaselineLaneDetector row_cut = MakeDetector(scene, true);
      const LaneDetection& d = row_cut.Process(frame, 0.0, face);
      ASSERT_TRUE(d.valid);
      EXPECT_LT(worst_line_m(d), 0.02) << "s " << s;
      EXPECT_NEAR(d.preview_error_m, truth_m, 0.01) << "s " << s;
      std::printf("straight s %.1f offset %.2f: worst line static %.1f mm, row cut %.1f mm\n", s,
                  offset_m, worst_line_m(fooled) * 1e3, worst_line_m(d) * 1e3);
    }
  }
}

// In the curve the trailer sits to the inside of the view and pulls the centre with it: the
// curve reads too gentle and the follower drifts out. (The row cut is not asserted here: beside
// the trailer a short dash of the divider carries a 2nd-order fit 0.4 m on to the preview point,
// the original's own weakness, off by up to 5 cm in single frames.)
TEST(BaselineLaneDetector, InTheCurveTheTrailerCorruptsTheStaticRoisCentre) {
  SimScene scene;
  const double gap_m = 0.6;
  for (const double s : {8.5, 10.0, 13.0, 17.5, 22.0}) {
    const Pose2 truck = scene.TruckAt(s, 0.0, 0.0);
    BaselineLaneDetector detector = MakeDetector(scene, false);
    const LaneDetection& d = detector.Process(scene.Render(truck, scene.TrailerAhead(s, gap_m)),
                                              0.0, scene.FaceSeenFrom(truck, s, gap_m));
    const double error_m = d.preview_error_m - scene.TruthAt(truck, kPreviewM).preview_error_m;
    EXPECT_GT(std::fabs(error_m), 0.02) << "s " << s;
    std::printf("curve s %.1f: static ROI centre error %.1f mm\n", s, error_m * 1e3);
  }
}

// The original's e1 extrapolates the chord from its preview row (1.04 m ahead of the lidar) to
// its trust row (0.59 m): in a curve that is the lane's heading halfway between them, not at the
// preview, some 0.04 rad less on the K-Track's radii.
TEST(BaselineLaneDetector, InACurveTheHeadingIsTheChordsFromTheTrustRowToThePreview) {
  SimScene scene;
  constexpr double kChordMidM = 0.5 * (kPreviewM + 0.30 + 0.5867);
  for (const double s : {10.0, 10.5, 11.0}) {
    const Pose2 truck = scene.TruckAt(s, 0.0, 0.0);
    BaselineLaneDetector detector = MakeDetector(scene, false);
    const LaneDetection& d = detector.Process(scene.Render(truck), 0.0, std::nullopt);
    ASSERT_TRUE(d.valid) << "s " << s;
    const double tangent_rad = scene.TruthAt(truck, kPreviewM).heading_error_rad;
    EXPECT_NEAR(d.heading_error_rad, scene.TruthAt(truck, kChordMidM).heading_error_rad, 0.015)
        << "s " << s;
    EXPECT_GT(std::fabs(d.heading_error_rad - tangent_rad), 0.025) << "s " << s;
  }
}

TEST(BaselineLaneDetector, KeepsTheOldFitWhenAPeakIsMissing) {
  SimScene scene;
  BaselineLaneDetector detector = MakeDetector(scene, false);
  const Pose2 truck = scene.TruckAt(2.0, 0.03, 0.0);
  const double before_m = detector.Process(scene.Render(truck), 0.0, std::nullopt).preview_error_m;
  const LaneDetection& d = detector.Process(cv::Mat::zeros(480, 640, CV_8UC1), 0.5, std::nullopt);
  EXPECT_TRUE(d.valid);
  EXPECT_DOUBLE_EQ(d.preview_error_m, before_m);
  EXPECT_DOUBLE_EQ(d.age_s, 0.5);
}

}  // namespace
}  // namespace cyclops::perception
