#include "cyclops/sim/camera_renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <optional>

#include "cyclops/common/testing/vector_paths.hpp"

namespace cyclops::sim {
namespace {

// A clean camera on a clean floor: no mottle, vignetting, noise or blur, so that levels are
// exact.
CameraConfig CleanCamera() {
  CameraConfig c;
  c.vignetting = 0.0;
  c.noise_dn = 0.0;
  return c;
}

struct Scene {
  Track track{"straight", {StraightRoad(12.0)}};
  PaintMap paint{track};
  FloorTexture clean_floor{paint, {.mottle = 0.0}, 1};
  FloorTexture floor{paint, {}, 1};
  const Road& road() const { return track.roads().front(); }
};

// A region mask of the frame's size with one block set.
cv::Mat BlockMask(const cv::Rect& block) {
  cv::Mat mask = cv::Mat::zeros(480, 640, CV_8UC1);
  mask(block).setTo(255);
  return mask;
}

// Sub-pixel columns where a row's level crosses halfway between floor and paint, rising and
// falling, searched in [u0, u1).
std::vector<double> HalfwayCrossings(const cv::Mat& image, int v, int u0, int u1, double floor,
                                     double paint) {
  std::vector<double> crossings;
  const double half = 0.5 * (floor + paint);
  for (int u = u0; u + 1 < u1; ++u) {
    const double a = image.at<std::uint8_t>(v, u);
    const double b = image.at<std::uint8_t>(v, u + 1);
    if ((a < half) != (b < half)) {
      crossings.push_back(u + (half - a) / (b - a));
    }
  }
  return crossings;
}

// The column where the floor line {y = offset} crosses image row v, by bisection along x;
// nothing where the line leaves the lens's valid field before the row.
std::optional<double> ProjectedColumn(const CameraRenderer& camera, const Pose2& pose,
                                      double offset, double v) {
  double near_x = pose.position.x_m + 0.36;
  double far_x = pose.position.x_m + 6.0;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (near_x + far_x);
    const auto p = camera.Project(pose, {mid, offset, 0.0});
    // Points too near image outside the lens's valid field; far ones approach the horizon.
    (!p || p->y() > v ? near_x : far_x) = mid;
  }
  const auto p = camera.Project(pose, {near_x, offset, 0.0});
  if (!p || std::fabs(p->y() - v) > 1e-6) {
    return std::nullopt;
  }
  return p->x();
}

TEST(CameraRenderer, LaneLinesLandWhereTheCameraModelProjectsThem) {
  const Scene scene;
  for (const CameraIntrinsics& lens :
       {CameraIntrinsics::WideLens(), CameraIntrinsics::OriginalTruck(0)}) {
    CameraConfig config = CleanCamera();
    config.intrinsics = lens;
    CameraRenderer camera(config, scene.clean_floor, 1);
    // In the outer lane, turned a little, so that lines cross the rows at an angle.
    const Pose2 pose{{1.0, -0.19}, 0.05};
    cv::Mat image;
    camera.Render(pose, {}, image);
    double worst_px = 0.0;
    int edges = 0;
    for (int v = 250; v < 475; v += 5) {
      // The right edge line (centre -0.35) and the left one (+0.35).
      for (const double centre : {-0.35, 0.35}) {
        const auto left = ProjectedColumn(camera, pose, centre + 0.01, v);
        const auto right = ProjectedColumn(camera, pose, centre - 0.01, v);
        if (!left || !right) {
          continue;
        }
        const double left_edge = *left;
        const double right_edge = *right;
        const int u0 = static_cast<int>(left_edge) - 6;
        const int u1 = static_cast<int>(right_edge) + 7;
        // Only where the lens model images the whole window (the Brown disk ends at 299 px).
        if (u0 < 0 || u1 > image.cols || !camera.model().Unproject({u0, v}) ||
            !camera.model().Unproject({u1, v})) {
          continue;
        }
        const auto found =
            HalfwayCrossings(image, v, u0, u1, scene.clean_floor.look().floor_level_dn,
                             scene.clean_floor.look().paint_level_dn);
        ASSERT_EQ(found.size(), 2u)
            << "row " << v << " line " << centre << " lens " << static_cast<int>(lens.model);
        worst_px =
            std::max({worst_px, std::fabs(found[0] - left_edge), std::fabs(found[1] - right_edge)});
        edges += 2;
      }
    }
    EXPECT_GT(edges, 100);
    EXPECT_LE(worst_px, 0.5);
    std::printf("lane-line edges: %d, worst %.3f px off the projection\n", edges, worst_px);
  }
}

TEST(CameraRenderer, ATrailerAheadHidesTheFloorBehindIt) {
  const Scene scene;
  CameraRenderer camera(CleanCamera(), scene.clean_floor, 1);
  const Pose2 pose{{1.0, -0.175}, 0.0};
  // A white trailer body, 1.2 m ahead of the camera: rear face at x = 2.54.
  const SceneBox trailer{{2.54 + 0.3, -0.175}, 0.0, 0.6, 0.2, 0.06, 0.3, 230.0};
  cv::Mat image;
  camera.Render(pose, {&trailer, 1}, image);
  const auto centre = camera.Project(pose, {2.54, -0.175, 0.18});
  const auto bottom = camera.Project(pose, {2.54, -0.175, 0.06});
  const auto left = camera.Project(pose, {2.54, -0.075, 0.18});
  ASSERT_TRUE(centre && bottom && left);
  const auto at = [&](double u, double v) {
    return static_cast<int>(
        image.at<std::uint8_t>(static_cast<int>(std::lround(v)), static_cast<int>(std::lround(u))));
  };
  EXPECT_EQ(at(centre->x(), centre->y()), 230);
  EXPECT_EQ(at(centre->x(), bottom->y() - 1.5), 230);
  EXPECT_EQ(at(centre->x(), bottom->y() + 1.5), 85);  // floor under the trailer's overhang
  EXPECT_EQ(at(left->x() + 1.5, centre->y()), 230);
  EXPECT_NE(at(left->x() - 1.5, centre->y()), 230);
}

// The renderer tests each box only inside its projected outline: a box seen obliquely through
// the fisheye's periphery, where its straight edges bend most, must still be drawn whole.
TEST(CameraRenderer, ABoxInThePeripheryIsDrawnWhole) {
  const Scene scene;
  CameraRenderer bare(CleanCamera(), scene.clean_floor, 1);
  CameraRenderer with_box(CleanCamera(), scene.clean_floor, 1);
  const Pose2 pose{{1.0, -0.175}, 0.0};
  // A tall post off to the left, 0.3 m ahead of the camera.
  // Dark: no face level (20, 15.6, 18) can equal a floor level (85 to 215) by chance.
  const SceneBox post{{1.64, 0.32}, 0.4, 0.12, 0.12, 0.0, 0.5, 20.0};
  cv::Mat floor_only;
  cv::Mat image;
  bare.Render(pose, {}, floor_only);
  with_box.Render(pose, {&post, 1}, image);
  cv::Mat changed;
  cv::compare(image, floor_only, changed, cv::CMP_NE);
  // Every visible point of the box's faces images onto a changed pixel.
  const Vec2 along = 0.06 * UnitVector(post.heading_rad);
  const Vec2 across = 0.06 * LeftNormal(post.heading_rad);
  int seen = 0;
  for (double a = -0.95; a <= 0.95; a += 0.05) {
    for (double z = 0.02; z <= 0.48; z += 0.02) {
      // The faces towards the camera: the rear end and the right side.
      for (const Vec2 p : {post.centre - along + a * across, post.centre - across + a * along}) {
        const auto pixel = with_box.Project(pose, {p.x_m, p.y_m, z});
        if (!pixel || pixel->x() < 1 || pixel->y() < 1 || pixel->x() > 638 || pixel->y() > 478) {
          continue;
        }
        ++seen;
        EXPECT_NE(changed.at<std::uint8_t>(static_cast<int>(std::lround(pixel->y())),
                                           static_cast<int>(std::lround(pixel->x()))),
                  0)
            << "at (" << pixel->x() << ", " << pixel->y() << ")";
      }
    }
  }
  EXPECT_GT(seen, 400);
  // And the box changes a region of the expected size, not the whole frame.
  EXPECT_GT(cv::countNonZero(changed), 2000);
  EXPECT_LT(cv::countNonZero(changed), 640 * 480 / 4);
}

TEST(CameraRenderer, ExposureNoiseAndVignettingBehave) {
  const Scene scene;
  const Pose2 pose{{1.0, -0.175}, 0.0};
  CameraConfig config = CleanCamera();
  config.noise_dn = 3.0;
  CameraRenderer camera(config, scene.clean_floor, 5);
  cv::Mat a;
  cv::Mat b;
  camera.Render(pose, {}, a);
  camera.Render(pose, {}, b);
  // Two frames of the same view differ only by noise: sigma of the difference sqrt(2) * 3.
  cv::Mat diff;
  cv::subtract(a, b, diff, cv::noArray(), CV_32F);
  cv::Scalar mean;
  cv::Scalar sigma;
  cv::meanStdDev(diff(cv::Rect(100, 300, 440, 150)), mean, sigma);
  EXPECT_NEAR(sigma[0], std::sqrt(2.0) * 3.0, 0.3);
  EXPECT_NEAR(mean[0], 0.0, 0.1);

  config = CleanCamera();
  config.exposure = 1.5;
  config.vignetting = 0.3;
  CameraRenderer bright(config, scene.clean_floor, 5);
  cv::Mat c;
  bright.Render(pose, {}, c);
  // The floor straight ahead, at the principal point's row: 1.5 x 85; paint clips at 255.
  const auto floor = bright.Project(pose, {2.0, -0.175, 0.0});
  ASSERT_TRUE(floor);
  const double rho = std::hypot(floor->x() - 320.0, floor->y() - 240.0) / std::hypot(320.0, 240.0);
  EXPECT_NEAR(c.at<std::uint8_t>(static_cast<int>(std::lround(floor->y())),
                                 static_cast<int>(std::lround(floor->x()))),
              1.5 * 85.0 * (1.0 - 0.3 * rho * rho), 1.0);
  double max_level = 0.0;
  cv::minMaxLoc(c, nullptr, &max_level);
  EXPECT_EQ(max_level, 255.0);
}

TEST(CameraRenderer, TheSameSeedRendersTheSameFrames) {
  const Scene scene;
  CameraConfig config;
  config.blur_px = 0.8;
  const Pose2 pose{{1.0, -0.175}, 0.02};
  const auto frames = [&](std::uint64_t seed) {
    CameraRenderer camera(config, scene.floor, seed);
    std::vector<cv::Mat> out(3);
    for (cv::Mat& m : out) {
      camera.Render(pose, {}, m);
    }
    return out;
  };
  const auto first = frames(9);
  const auto again = frames(9);
  const auto other = frames(10);
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(cv::norm(first[i], again[i], cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(first[i], other[i], cv::NORM_L1), 0.0);
  }
  EXPECT_GT(cv::norm(first[0], first[1], cv::NORM_L1), 0.0);  // fresh noise every frame
}

}  // namespace
}  // namespace cyclops::sim

namespace cyclops::sim {
namespace {

// Drawing only a region draws exactly what the whole frame has there, noise and all, and in
// the short gaps on a row between its spans, and nothing elsewhere, whether its pixels are drawn
// in runs or, like a sparse grid's, one by one; a whole frame can still be asked for.
TEST(CameraRenderer, ARegionDrawsOnlyItsPixelsAndThemUnchanged) {
  Scene scene;
  CameraConfig config;
  config.noise_dn = 2.0;
  CameraRenderer whole(config, scene.floor, 3);
  CameraRenderer part(config, scene.floor, 3);
  cv::Mat mask = BlockMask(cv::Rect(100, 250, 400, 220));
  for (int v = 0; v < 480; v += 4) {
    for (int u = 0; u < 640; u += 4) {
      mask.at<std::uint8_t>(v, u) = 255;
    }
  }
  // On row 101: spans 6 px apart, a pixel 2 px beyond the second and one 11 px beyond that.
  cv::Mat row = mask.row(101);
  row.colRange(20, 30).setTo(255);
  row.colRange(36, 46).setTo(255);
  row.at<std::uint8_t>(48) = 255;
  row.at<std::uint8_t>(60) = 255;
  ASSERT_TRUE(part.SetRegion(mask).ok());
  const Pose2 pose{{2.0, -0.175}, 0.0};
  const std::vector<SceneBox> trailer = {{{2.54 + 0.6, -0.175}, 0.0, 0.6, 0.2, 0.06, 0.3, 230.0}};
  cv::Mat full;
  cv::Mat sparse;
  whole.Render(pose, trailer, full);
  part.Render(pose, trailer, sparse);
  // The grid's pixels are drawn alone, without its gaps of 3 px; the gaps on row 101 up to the
  // pixel 2 px beyond the second span are drawn, not the 11 px to the last.
  cv::Mat drawn = mask.clone();
  drawn.row(101).colRange(20, 49).setTo(255);
  cv::Mat expected = cv::Mat::zeros(480, 640, CV_8UC1);
  full.copyTo(expected, drawn);
  EXPECT_EQ(cv::countNonZero(sparse != expected), 0);
  // The trailer is drawn on the grid's lone pixels too (above the block), not just the floor.
  CameraRenderer no_trailer(config, scene.floor, 3);  // the same noise draws as `part`'s first
  ASSERT_TRUE(no_trailer.SetRegion(mask).ok());
  cv::Mat floor_only;
  no_trailer.Render(pose, {}, floor_only);
  EXPECT_GT(cv::countNonZero(floor_only.rowRange(0, 250) != sparse.rowRange(0, 250)), 20);
  // A mask of another size is refused, by its size, and the whole frame is drawn.
  CameraRenderer misfit(config, scene.floor, 3);
  const Status refused = misfit.SetRegion(cv::Mat::zeros(240, 320, CV_8UC1));
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("not 320x240"), std::string::npos) << refused.message();
  cv::Mat misfit_frame;
  misfit.Render(pose, trailer, misfit_frame);
  EXPECT_EQ(cv::countNonZero(misfit_frame != full), 0);
  cv::Mat again;
  whole.Render(pose, trailer, full);  // each renderer's second frame: the same noise draws
  part.Render(pose, trailer, again, /*whole_frame=*/true);
  EXPECT_EQ(cv::countNonZero(again != full), 0);
}

// The renderer's own frame is what Render draws into a fresh image, frame after frame, though
// it clears outside the region only after a whole frame or a new region; a copy of the
// renderer has a frame of its own.
TEST(CameraRenderer, ItsOwnFrameIsTheSameAsAFreshOne) {
  Scene scene;
  CameraConfig config;
  config.noise_dn = 2.0;
  CameraRenderer fresh(config, scene.floor, 5);
  CameraRenderer own(config, scene.floor, 5);
  const cv::Mat other = BlockMask(cv::Rect(0, 0, 640, 200));
  for (CameraRenderer* camera : {&fresh, &own}) {
    ASSERT_TRUE(camera->SetRegion(BlockMask(cv::Rect(200, 300, 240, 150))).ok());
  }
  const std::vector<SceneBox> trailer = {{{2.54 + 0.6, -0.175}, 0.0, 0.6, 0.2, 0.06, 0.3, 230.0}};
  for (int k = 0; k < 6; ++k) {
    const Pose2 pose{{2.0 + 0.04 * k, -0.175}, 0.01 * k};
    const bool whole = k == 2;
    if (k == 4) {  // a new region: the old one's pixels must go
      ASSERT_TRUE(fresh.SetRegion(other).ok());
      ASSERT_TRUE(own.SetRegion(other).ok());
    }
    cv::Mat expected;
    fresh.Render(pose, trailer, expected, whole);
    const cv::Mat& frame = own.RenderFrame(pose, trailer, whole);
    ASSERT_EQ(cv::countNonZero(frame != expected), 0) << "frame " << k;
  }
  CameraRenderer copy = own;
  const Pose2 pose{{2.3, -0.175}, 0.0};
  const cv::Mat& mine = own.RenderFrame(pose, trailer);
  const cv::Mat& its = copy.RenderFrame(pose, trailer);
  EXPECT_NE(mine.data, its.data);
}

// The far floor is drawn only where the floor is farther than its distance: the near rows are
// the same bits, and beyond, the coarser floor differs by little more than its fine mottle.
TEST(CameraRenderer, AFarFloorIsDrawnOnlyBeyondItsDistance) {
  Scene scene;
  const FloorTexture far_floor(scene.paint, {}, 1, FloorDetail::Far());
  CameraConfig config;
  CameraRenderer near_only(config, scene.floor, 3);
  CameraRenderer with_far(config, scene.floor, 3, {&far_floor, 1.5});
  const Pose2 pose{{2.0, -0.175}, 0.02};
  cv::Mat a;
  cv::Mat b;
  near_only.Render(pose, {}, a);
  with_far.Render(pose, {}, b);
  // The bottom 120 rows see the floor within a metre of the camera.
  EXPECT_EQ(cv::countNonZero(a.rowRange(360, 480) != b.rowRange(360, 480)), 0);
  EXPECT_GT(cv::countNonZero(a != b), 5000);
  cv::Mat difference;
  cv::absdiff(a, b, difference);
  EXPECT_LT(cv::mean(difference)[0], 2.0);
}

// The AVX2 and AVX-512 paths and the one-pixel path draw the same bits, in whole frames, in
// runs and on a sparse grid's lone pixels.
class CameraRendererPath : public VectorPathTest {};

TEST_P(CameraRendererPath, VectorisedFramesMatchTheOnePixelPath) {
  Scene scene;
  FloorTexture one_point_floor(scene.paint, {}, 1);
  one_point_floor.AllowVectors(false);
  cv::Mat grid = cv::Mat::zeros(480, 640, CV_8UC1);
  for (int v = 2; v < 480; v += 4) {
    for (int u = 2; u < 640; u += 4) {
      grid.at<std::uint8_t>(v, u) = 255;
    }
  }
  // Every 4th row has a run too, of every length mod 16 and from several columns.
  for (int v = 0; v < 480; v += 4) {
    const int start = (v / 4) % 13;
    const int length = 1 + (v / 4) * 5 % (640 - start);
    grid.row(v).colRange(start, start + length) = 255;
  }
  const VectorWidth width = GetParam();
  for (const CameraIntrinsics& lens :
       {CameraIntrinsics::WideLens(), CameraIntrinsics::OriginalTruck(1)}) {
    for (const bool sparse : {false, true}) {
      CameraConfig config;
      config.intrinsics = lens;
      CameraRenderer vectorised(config, scene.floor, 4);
      vectorised.AllowVectors(width);
      CameraRenderer one_pixel(config, one_point_floor, 4);
      one_pixel.AllowVectors(false);
      if (sparse) {
        ASSERT_TRUE(vectorised.SetRegion(grid).ok());
        ASSERT_TRUE(one_pixel.SetRegion(grid).ok());
      }
      const std::vector<SceneBox> trailer = {
          {{2.54 + 0.6, -0.175}, 0.05, 0.6, 0.2, 0.06, 0.3, 230.0}};
      for (const double x_m : {2.0, 5.5}) {
        const Pose2 pose{{x_m, -0.175}, 0.03};
        cv::Mat a;
        cv::Mat b;
        vectorised.Render(pose, trailer, a);
        one_pixel.Render(pose, trailer, b);
        EXPECT_EQ(cv::countNonZero(a != b), 0)
            << "lens " << static_cast<int>(lens.model) << (sparse ? ", grid" : ", whole frame")
            << ", vectors " << static_cast<int>(width);
        EXPECT_GT(cv::countNonZero(a), sparse ? 10000 : 200000);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, CameraRendererPath, VectorPathsOnly(), VectorPathName);

// A twin shares its kind's tables and floor and draws the same view, with noise of its own.
TEST(CameraRenderer, ATwinDrawsTheSameViewWithItsOwnNoise) {
  Scene scene;
  CameraConfig quiet = CleanCamera();
  const CameraRenderer kind(quiet, scene.clean_floor, 1);
  CameraRenderer twin = kind.Twin(2);
  CameraRenderer alone(quiet, scene.clean_floor, 2);
  const Pose2 pose{{2.0, -0.175}, 0.0};
  cv::Mat a;
  cv::Mat b;
  twin.Render(pose, {}, a);
  alone.Render(pose, {}, b);
  EXPECT_EQ(cv::countNonZero(a != b), 0);

  CameraConfig noisy;
  noisy.noise_dn = 2.0;
  CameraRenderer first(noisy, scene.floor, 1);
  CameraRenderer second = first.Twin(2);
  first.Render(pose, {}, a);
  second.Render(pose, {}, b);
  EXPECT_GT(cv::norm(a, b, cv::NORM_L1), 0.0);
  cv::Mat diff;
  cv::subtract(a, b, diff, cv::noArray(), CV_32F);
  cv::Scalar mean;
  cv::Scalar sigma;
  cv::meanStdDev(diff(cv::Rect(100, 300, 440, 150)), mean, sigma);
  EXPECT_NEAR(mean[0], 0.0, 0.2);  // the same view under the noise
  EXPECT_NEAR(sigma[0], std::sqrt(2.0) * 2.0, 0.4);
}

}  // namespace
}  // namespace cyclops::sim
