#include "cyclops/perception/camera_health.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <optional>

namespace cyclops::perception {
namespace {

constexpr double kFramePeriod_s = 1.0 / 30.0;
constexpr double kMoving_mps = 0.8;

// A lab floor with lane tape and clutter: textured, mid-grey, nothing clipped.
cv::Mat Scene() {
  cv::Mat scene(480, 640, CV_8UC1);
  for (int y = 0; y < scene.rows; ++y) {
    for (int x = 0; x < scene.cols; ++x) {
      scene.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(60 + y / 6 + x / 16);
    }
  }
  cv::line(scene, {200, 479}, {290, 200}, cv::Scalar(200), 12);
  cv::line(scene, {440, 479}, {350, 200}, cv::Scalar(200), 12);
  cv::rectangle(scene, {280, 80}, {360, 170}, cv::Scalar(30), cv::FILLED);
  cv::circle(scene, {100, 120}, 40, cv::Scalar(170), cv::FILLED);
  return scene;
}

cv::Mat WithNoise(const cv::Mat& image, double sigma_dn, cv::RNG& rng) {
  cv::Mat noise(image.size(), CV_16SC(image.channels()));
  rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma_dn);
  cv::Mat out;
  image.convertTo(out, CV_16S);
  out += noise;
  out.convertTo(out, image.type());
  return out;
}

// The same frame every time (a replayed buffer).
auto Same(const cv::Mat& frame) {
  return [&frame]() -> const cv::Mat& { return frame; };
}

// Drives a monitor at 30 Hz and says when a fault bit first appeared or disappeared.
class Drive {
 public:
  explicit Drive(const CameraHealthParams& params = {}) : health_(params) {}

  // Feeds `frames` frames from `make()`; returns the stamp at which `bit` first became `want`
  // (checked after each frame), if it did.
  template <typename MakeFrame>
  std::optional<double> Feed(MakeFrame make, int frames, double speed_mps, std::uint32_t bit,
                             bool want) {
    std::optional<double> when;
    for (int i = 0; i < frames; ++i, ++frame_) {
      last_ = health_.Update(make(), t_s(), speed_mps);
      if (!when && ((last_.faults & bit) != 0) == want) {
        when = t_s();
      }
    }
    return when;
  }

  double t_s() const { return frame_ * kFramePeriod_s; }
  const CameraHealthStatus& last() const { return last_; }
  CameraHealth& health() { return health_; }

 private:
  CameraHealth health_;
  CameraHealthStatus last_;
  int frame_ = 0;
};

// Raised no earlier than the latency and within a frame of it.
void ExpectAfterLatency(std::optional<double> when_s, double onset_s, double latency_s) {
  ASSERT_TRUE(when_s.has_value());
  EXPECT_GE(*when_s - onset_s, latency_s - 1e-6);
  EXPECT_LT(*when_s - onset_s, latency_s + kFramePeriod_s + 1e-6);
}

TEST(CameraHealth, NoisyStaticSceneWhileMovingIsHealthy) {
  Drive drive;
  cv::RNG rng(1);
  const cv::Mat scene = Scene();
  const auto any_fault =
      drive.Feed([&] { return WithNoise(scene, 2.0, rng); }, 90, kMoving_mps, 0xFFFFFFFFU, true);
  EXPECT_FALSE(any_fault.has_value()) << "fault at " << *any_fault << " s";
  EXPECT_TRUE(drive.last().healthy);
  ASSERT_TRUE(drive.last().stats.mean_abs_diff_dn.has_value());
  // Two frames' noise: |N(0, 2 sqrt 2)| averages 2.26 DN (less where 8 bits round it off).
  EXPECT_GT(*drive.last().stats.mean_abs_diff_dn, 1.5);
  EXPECT_GT(drive.last().stats.std_dn, 20.0);
}

TEST(CameraHealth, ReplayedFrameWhileMovingIsFrozenAfterItsLatency) {
  Drive drive;
  cv::RNG rng(2);
  const cv::Mat scene = Scene();
  drive.Feed([&] { return WithNoise(scene, 2.0, rng); }, 30, kMoving_mps, kCameraFrozen, true);
  const cv::Mat replayed = WithNoise(scene, 2.0, rng);
  // The first replay is new to the monitor; the repeats start one frame later.
  drive.Feed(Same(replayed), 1, kMoving_mps, kCameraFrozen, true);
  const double onset_s = drive.t_s();
  const auto frozen_at = drive.Feed(Same(replayed), 30, kMoving_mps, kCameraFrozen, true);
  ExpectAfterLatency(frozen_at, onset_s, CameraHealthParams{}.frozen_latency_s);
  EXPECT_FALSE(drive.last().healthy);
  EXPECT_EQ(drive.last().faults, kCameraFrozen);
  EXPECT_DOUBLE_EQ(*drive.last().stats.mean_abs_diff_dn, 0.0);
  EXPECT_NEAR(drive.last().since_s, *frozen_at, 1e-9);

  // Live again: cleared once it has been absent for recovery_s.
  const double live_s = drive.t_s();
  const auto cleared_at =
      drive.Feed([&] { return WithNoise(scene, 2.0, rng); }, 30, kMoving_mps, kCameraFrozen, false);
  ExpectAfterLatency(cleared_at, live_s, CameraHealthParams{}.recovery_s);
  EXPECT_TRUE(drive.last().healthy);
}

TEST(CameraHealth, StandstillDoesNotAlarmAndMovingOffDoes) {
  Drive drive;
  cv::RNG rng(3);
  const cv::Mat still = WithNoise(Scene(), 2.0, rng);
  // A noise-free sensor (or a denoiser) at a standstill gives identical frames: normal.
  EXPECT_FALSE(drive.Feed(Same(still), 90, 0.0, kCameraFrozen, true).has_value());
  EXPECT_FALSE(drive.Feed(Same(still), 30, 0.04, kCameraFrozen, true).has_value());
  EXPECT_TRUE(drive.last().healthy);
  const double moving_s = drive.t_s();
  const auto frozen_at = drive.Feed(Same(still), 30, kMoving_mps, kCameraFrozen, true);
  ExpectAfterLatency(frozen_at, moving_s, CameraHealthParams{}.frozen_latency_s);
}

// A truck that stopped because its camera froze must not drive off because standing still
// made the repeated frames look normal.
TEST(CameraHealth, AFrozenCameraStaysFrozenWhenTheTruckStops) {
  Drive drive;
  cv::RNG rng(5);
  const cv::Mat scene = Scene();
  drive.Feed([&] { return WithNoise(scene, 2.0, rng); }, 10, kMoving_mps, kCameraFrozen, true);
  const cv::Mat replayed = WithNoise(scene, 2.0, rng);
  ASSERT_TRUE(drive.Feed(Same(replayed), 20, kMoving_mps, kCameraFrozen, true).has_value());
  EXPECT_FALSE(drive.Feed(Same(replayed), 90, 0.0, kCameraFrozen, false).has_value());
  EXPECT_FALSE(drive.last().healthy);
  // A live picture again clears it, moving or not.
  EXPECT_TRUE(drive.Feed([&] { return WithNoise(scene, 2.0, rng); }, 10, 0.0, kCameraFrozen, false)
                  .has_value());
}

TEST(CameraHealth, StampThatDoesNotAdvanceIsFrozenEvenAtStandstill) {
  CameraHealth health;
  cv::RNG rng(4);
  const cv::Mat scene = Scene();
  int frame = 0;
  for (; frame < 30; ++frame) {
    health.Update(WithNoise(scene, 2.0, rng), frame * kFramePeriod_s, 0.0);
    EXPECT_TRUE(health.Check(frame * kFramePeriod_s).healthy);
  }
  // The driver keeps handing over its last buffer, stamp and all, while the clock moves on.
  const double stuck_s = (frame - 1) * kFramePeriod_s;
  const cv::Mat stuck = WithNoise(scene, 2.0, rng);
  std::optional<double> frozen_at;
  for (; frame < 60; ++frame) {
    const double t_s = frame * kFramePeriod_s;
    health.Update(stuck, stuck_s, 0.0);
    const CameraHealthStatus s = health.Check(t_s);
    // Frames do come, so this is no timeout.
    EXPECT_EQ(s.faults & kCameraTimeout, 0U) << t_s;
    if (!frozen_at && (s.faults & kCameraFrozen) != 0) {
      frozen_at = t_s;
    }
  }
  ExpectAfterLatency(frozen_at, stuck_s, CameraHealthParams{}.frozen_latency_s);
}

TEST(CameraHealth, BlackFramesAfterTheirLatencyAndNotFrozen) {
  Drive drive;
  cv::RNG rng(5);
  const cv::Mat scene = Scene();
  drive.Feed([&] { return WithNoise(scene, 2.0, rng); }, 15, kMoving_mps, kCameraBlack, true);
  const cv::Mat black(480, 640, CV_8UC1, cv::Scalar(3));
  const double onset_s = drive.t_s();
  const auto black_at = drive.Feed(Same(black), 30, kMoving_mps, kCameraBlack, true);
  ExpectAfterLatency(black_at, onset_s, CameraHealthParams{}.black_latency_s);
  // Identical black frames at speed: black explains them, so neither frozen nor low contrast.
  EXPECT_EQ(drive.last().faults, kCameraBlack);

  const double live_s = drive.t_s();
  const auto cleared_at =
      drive.Feed([&] { return WithNoise(scene, 2.0, rng); }, 30, kMoving_mps, kCameraBlack, false);
  ExpectAfterLatency(cleared_at, live_s, CameraHealthParams{}.recovery_s);
}

TEST(CameraHealth, OneBlackFrameDoesNotRaise) {
  Drive drive;
  cv::RNG rng(6);
  const cv::Mat scene = Scene();
  const cv::Mat black(480, 640, CV_8UC1, cv::Scalar(0));
  drive.Feed([&] { return WithNoise(scene, 2.0, rng); }, 15, kMoving_mps, kCameraBlack, true);
  drive.Feed(Same(black), 1, kMoving_mps, kCameraBlack, true);
  EXPECT_FALSE(
      drive.Feed([&] { return WithNoise(scene, 2.0, rng); }, 30, kMoving_mps, 0xFFFFFFFFU, true)
          .has_value());
}

TEST(CameraHealth, SaturatedFramesAfterTheirLatency) {
  Drive drive;
  cv::RNG rng(7);
  const cv::Mat scene = Scene();
  // Half the frame blown out is glare, not yet saturation (threshold 60%).
  cv::Mat half = scene.clone();
  half.rowRange(0, 240).setTo(255);
  EXPECT_FALSE(
      drive.Feed([&] { return WithNoise(half, 2.0, rng); }, 30, kMoving_mps, kCameraSaturated, true)
          .has_value());
  cv::Mat most = scene.clone();
  most.rowRange(0, 360).setTo(255);
  const double onset_s = drive.t_s();
  const auto saturated_at = drive.Feed([&] { return WithNoise(most, 2.0, rng); }, 30, kMoving_mps,
                                       kCameraSaturated, true);
  ExpectAfterLatency(saturated_at, onset_s, CameraHealthParams{}.saturated_latency_s);
  EXPECT_NEAR(drive.last().stats.saturated_fraction, 0.75, 0.05);
  EXPECT_EQ(drive.last().faults, kCameraSaturated);
}

TEST(CameraHealth, LowContrastAfterItsLatency) {
  Drive drive;
  cv::RNG rng(8);
  const cv::Mat scene = Scene();
  drive.Feed([&] { return WithNoise(scene, 2.0, rng); }, 15, kMoving_mps, kCameraLowContrast, true);
  // A fogged lens: a flat grey with the sensor's noise.
  const cv::Mat fog(480, 640, CV_8UC1, cv::Scalar(140));
  const double onset_s = drive.t_s();
  const auto low_at = drive.Feed([&] { return WithNoise(fog, 1.5, rng); }, 30, kMoving_mps,
                                 kCameraLowContrast, true);
  ExpectAfterLatency(low_at, onset_s, CameraHealthParams{}.low_contrast_latency_s);
  EXPECT_EQ(drive.last().faults, kCameraLowContrast);
  EXPECT_LT(drive.last().stats.std_dn, 2.0);
}

TEST(CameraHealth, TimeoutWhenFramesStopAndClearOnTheNext) {
  CameraHealth health;
  const cv::Mat scene = Scene();
  cv::RNG rng(9);
  health.Update(WithNoise(scene, 2.0, rng), 1.0, kMoving_mps);
  EXPECT_TRUE(health.Check(1.19).healthy);
  const CameraHealthStatus late = health.Check(1.21);
  EXPECT_EQ(late.faults, kCameraTimeout);
  EXPECT_DOUBLE_EQ(late.since_s, 1.21);
  EXPECT_EQ(health.Check(5.0).faults, kCameraTimeout);
  EXPECT_TRUE(health.Update(WithNoise(scene, 2.0, rng), 5.0, kMoving_mps).healthy);
}

TEST(CameraHealth, TimeoutWhenNoFrameEverComes) {
  CameraHealth health;
  EXPECT_TRUE(health.Check(10.0).healthy);
  EXPECT_TRUE(health.Check(10.2).healthy);
  EXPECT_EQ(health.Check(10.25).faults, kCameraTimeout);
}

TEST(CameraHealth, UnusableFramesAreNotFrames) {
  CameraHealth health;
  cv::RNG rng(10);
  health.Update(WithNoise(Scene(), 2.0, rng), 0.0, kMoving_mps);
  const cv::Mat floats(480, 640, CV_32FC1, cv::Scalar(0.5));
  for (int frame = 1; frame < 15; ++frame) {
    health.Update(floats, frame * kFramePeriod_s, kMoving_mps);
    health.Update(cv::Mat(), frame * kFramePeriod_s, kMoving_mps);
  }
  EXPECT_EQ(health.Check(0.5).faults, kCameraTimeout);
}

TEST(CameraHealth, BgrStatisticsMatchGray) {
  cv::RNG rng(11);
  cv::Mat bgr(480, 640, CV_8UC3);
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(bgr, bgr, cv::Size(0, 0), 3.0);
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  CameraHealth from_bgr;
  CameraHealth from_gray;
  const CameraFrameStats a = from_bgr.Update(bgr, 0.0, 0.0).stats;
  const CameraFrameStats b = from_gray.Update(gray, 0.0, 0.0).stats;
  EXPECT_NEAR(a.mean_dn, b.mean_dn, 0.5);
  EXPECT_NEAR(a.std_dn, b.std_dn, 0.5);
  EXPECT_FALSE(a.mean_abs_diff_dn.has_value());

  // The grid's figures are the full frame's, near enough.
  cv::Scalar mean;
  cv::Scalar stddev;
  cv::meanStdDev(gray, mean, stddev);
  EXPECT_NEAR(b.mean_dn, mean[0], 0.5);
  EXPECT_NEAR(b.std_dn, stddev[0], 0.5);
}

// Exact figures over a grid of every pixel of a large frame (more samples than one pass of
// 32-bit sums can hold), over the usual rows and over other grids, against OpenCV's.
TEST(CameraHealth, GridStatisticsAreExactForLargeFramesAndEveryStep) {
  for (const auto& [row_step, column_step] :
       std::initializer_list<std::pair<int, int>>{{1, 1}, {3, 3}, {4, 4}, {16, 1}, {5, 2}}) {
    CameraHealthParams params;
    params.row_step_px = row_step;
    params.column_step_px = column_step;
    CameraHealth health(params);
    cv::RNG rng(static_cast<std::uint64_t>(20 + 100 * row_step + column_step));
    cv::Mat first(1024, 1100, CV_8UC1);
    rng.fill(first, cv::RNG::UNIFORM, 0, 256);
    cv::Mat second(first.size(), CV_8UC1);
    rng.fill(second, cv::RNG::UNIFORM, 0, 256);
    health.Update(first, 0.0, kMoving_mps);
    const CameraFrameStats stats = health.Update(second, kFramePeriod_s, kMoving_mps).stats;
    // The grid as CameraHealth reads it: from half a step in, every step-th row and column.
    const auto grid_of = [rs = row_step, cs = column_step](const cv::Mat& frame) {
      cv::Mat grid((frame.rows - 1 - rs / 2) / rs + 1, (frame.cols - 1 - cs / 2) / cs + 1, CV_8UC1);
      for (int r = 0; r < grid.rows; ++r) {
        for (int c = 0; c < grid.cols; ++c) {
          grid.at<std::uint8_t>(r, c) = frame.at<std::uint8_t>(rs / 2 + r * rs, cs / 2 + c * cs);
        }
      }
      return grid;
    };
    const cv::Mat grid = grid_of(second);
    const cv::Mat before = grid_of(first);
    cv::Scalar mean;
    cv::Scalar stddev;
    cv::meanStdDev(grid, mean, stddev);
    const double n = static_cast<double>(grid.total());
    EXPECT_NEAR(stats.mean_dn, mean[0], 1e-9) << row_step << "x" << column_step;
    EXPECT_NEAR(stats.std_dn, stddev[0], 1e-6) << row_step << "x" << column_step;
    EXPECT_NEAR(stats.saturated_fraction, cv::countNonZero(grid >= params.saturated_level_dn) / n,
                1e-12)
        << row_step << "x" << column_step;
    ASSERT_TRUE(stats.mean_abs_diff_dn.has_value());
    EXPECT_NEAR(*stats.mean_abs_diff_dn, cv::norm(grid, before, cv::NORM_L1) / n, 1e-9)
        << row_step << "x" << column_step;
  }
}

// A renderer that draws only PixelsRead's pixels (the simulator's) must give the same figures
// as a whole frame.
TEST(CameraHealth, ReadsOnlyThePixelsItSaysItReads) {
  for (const auto& [row_step, column_step] :
       std::initializer_list<std::pair<int, int>>{{16, 1}, {4, 4}, {5, 2}, {1, 7}}) {
    CameraHealthParams params;
    params.row_step_px = row_step;
    params.column_step_px = column_step;
    cv::RNG rng(static_cast<std::uint64_t>(40 + 100 * row_step + column_step));
    cv::Mat first(480, 640, CV_8UC1);
    rng.fill(first, cv::RNG::UNIFORM, 0, 256);
    cv::Mat second(first.size(), CV_8UC1);
    rng.fill(second, cv::RNG::UNIFORM, 0, 256);
    CameraHealth whole(params);
    CameraHealth masked(params);
    const cv::Mat read = masked.PixelsRead(first.size());
    EXPECT_EQ(cv::countNonZero(read), 640 / column_step * ((480 - 1 - row_step / 2) / row_step + 1))
        << row_step << "x" << column_step;
    whole.Update(first, 0.0, kMoving_mps);
    masked.Update(first & read, 0.0, kMoving_mps);
    const CameraFrameStats a = whole.Update(second, kFramePeriod_s, kMoving_mps).stats;
    const CameraFrameStats b = masked.Update(second & read, kFramePeriod_s, kMoving_mps).stats;
    EXPECT_EQ(a.mean_dn, b.mean_dn) << row_step << "x" << column_step;
    EXPECT_EQ(a.std_dn, b.std_dn) << row_step << "x" << column_step;
    EXPECT_EQ(a.saturated_fraction, b.saturated_fraction) << row_step << "x" << column_step;
    EXPECT_EQ(a.mean_abs_diff_dn, b.mean_abs_diff_dn) << row_step << "x" << column_step;
  }
}

TEST(CameraHealth, SizeChangeRestartsTheComparison) {
  CameraHealth health;
  cv::RNG rng(12);
  const cv::Mat scene = Scene();
  health.Update(scene, 0.0, kMoving_mps);
  cv::Mat small;
  cv::resize(scene, small, cv::Size(320, 240));
  EXPECT_FALSE(health.Update(small, kFramePeriod_s, kMoving_mps).stats.mean_abs_diff_dn);
  EXPECT_TRUE(health.Update(small, 2 * kFramePeriod_s, kMoving_mps).stats.mean_abs_diff_dn);
}

}  // namespace
}  // namespace cyclops::perception
