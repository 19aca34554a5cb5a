#include "cyclops/control/lateral/lane_keeping.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace cyclops::control {
namespace {

constexpr double kDegPerPx = 831.0 * 3.14159265358979323846 / 180.0;

TEST(LaneKeeping, OnThePathItSteersStraight) {
  LaneKeeping lk;
  EXPECT_EQ(lk.Update(0.0, 0.0, 1.0, 0.02).steer_rad, 0.0);
}

TEST(LaneKeeping, LeftOfThePathItSteersRight) {
  LaneKeeping lk;
  const auto out = lk.Update(0.02, 0.0, 0.5, 1.0);
  EXPECT_LT(out.steer_rad, 0.0);
  EXPECT_NEAR(out.steer_rad, -2.18 * 0.02 * 2, 1e-12);
}

TEST(LaneKeeping, TheHeadingCarriesThePreviewErrorBack) {
  // Pointing left of the path with no preview error: the truck is right of it near its axle
  // (e = -L tan θ), so K pulls left while K_L is idle.
  LaneKeeping lk;
  const auto out = lk.Update(0.0, 0.05, 0.5, 1.0);
  EXPECT_NEAR(out.lateral_error_m, -1.24 * std::tan(0.05), 1e-12);
  EXPECT_NEAR(out.steer_rad, 2.18 * 1.24 * std::tan(0.05), 1e-12);
}

TEST(LaneKeeping, LimitsAngleAndRate) {
  LaneKeeping lk;
  EXPECT_NEAR(lk.Update(-1.0, 0.0, 0.5, 0.02).steer_rad, 0.1, 1e-12);  // 5 rad/s for 20 ms
  for (int k = 0; k < 100; ++k) {
    lk.Update(-1.0, 0.0, 0.5, 0.02);
  }
  EXPECT_DOUBLE_EQ(lk.steer_rad(), 0.40);
}

TEST(LaneKeeping, TheOriginalGainsFollowItsTables) {
  const auto lv = LaneKeepingParams::OriginalTruck(0);
  EXPECT_NEAR(lv.k_rad_per_m.At(0.5), 0.15 * kDegPerPx, 1e-9);
  // shared/reference/original-implementation.md 4.3's evaluated table, to its 4 digits.
  EXPECT_NEAR(lv.k_rad_per_m.At(1.0) / kDegPerPx, 0.0794, 5e-5);
  EXPECT_NEAR(lv.kl_rad_per_m.At(1.0) / kDegPerPx, 0.1070, 5e-5);
  EXPECT_NEAR(lv.k_rad_per_m.At(2.0) / kDegPerPx, 0.0600, 5e-5);  // capped at 1.2 m/s
  const auto fv2 = LaneKeepingParams::OriginalTruck(2);
  EXPECT_NEAR(fv2.k_rad_per_m.At(0.3) / kDegPerPx, 0.200, 1e-9);
  EXPECT_NEAR(fv2.kl_rad_per_m.At(0.8) / kDegPerPx, 0.1407, 5e-5);
}

// A kinematic bicycle (wheelbase 0.3 m) 10 cm left of a straight path at 0.8 m/s, with the
// preview 1.34 m ahead of its rear axle: it returns to the path and stays in its lane.
TEST(LaneKeeping, ClosedLoopReturnsToAStraightPath) {
  LaneKeeping lk(LaneKeepingParams::OriginalTruck(1));
  const double dt = 1.0 / 30.0;
  const double v = 0.8;
  const double preview_m = 1.34;
  double y = 0.10;
  double heading = 0.0;
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double e_l = y + preview_m * std::tan(heading);
    const double steer = lk.Update(e_l, heading, v, dt).steer_rad;
    heading += v / 0.3 * std::tan(steer) * dt;
    y += v * std::sin(heading) * dt;
    worst = std::max(worst, std::fabs(y));
    if (k > 200) {
      EXPECT_LT(std::fabs(y), 0.005) << "at " << k * dt << " s";
    }
  }
  EXPECT_LT(worst, 0.175);  // half the 35 cm lane
}

}  // namespace
}  // namespace cyclops::control
