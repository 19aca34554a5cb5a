#include "cyclops/control/longitudinal/gap_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace cyclops::control {
namespace {

TEST(GapController, NothingBeforeTheFirstGap) {
  const GapController gap;
  EXPECT_EQ(gap.Reference(1.0), 0.0);
}

TEST(GapController, FeedsThePredecessorForwardAtTheReferenceGap) {
  GapController gap;
  gap.OnGap(1.2, 1.2, 0.0, 0.0);
  gap.OnGap(1.2, 1.2, 0.1, 0.0);
  EXPECT_DOUBLE_EQ(gap.Reference(0.8), 0.8);
}

TEST(GapController, SlowsWhenTooCloseAndSpeedsUpWhenTooFar) {
  GapController gap;              // K_GP 0.5
  gap.OnGap(1.0, 1.2, 0.0, 0.0);  // 0.2 m too close
  EXPECT_NEAR(gap.Reference(1.0), 0.9, 1e-12);
  gap.Reset();
  gap.OnGap(1.6, 1.2, 0.0, 0.0);  // 0.4 m too far
  EXPECT_NEAR(gap.Reference(1.0), 1.2, 1e-12);
}

TEST(GapController, SaturatesToZeroAndTheLaneLimit) {
  GapController gap;
  gap.OnGap(0.2, 1.2, 0.0, 0.0);
  EXPECT_EQ(gap.Reference(0.3), 0.0);
  gap.Reset();
  gap.OnGap(3.0, 1.2, 0.0, 0.0);
  EXPECT_EQ(gap.Reference(1.3), 1.4);
}

TEST(GapController, TheDerivativeBrakesAClosingGapThroughItsFilter) {
  GapControllerParams p;
  p.derivative_cutoff_hz = 1.0;
  GapController gap(p);
  // Closing at 0.5 m/s, measured at 10 Hz: d̃ grows at 0.5 m/s.
  double gap_m = 1.2;
  for (int k = 0; k <= 30; ++k) {
    gap.OnGap(gap_m, 1.2, 0.1 * k, 0.0);
    gap_m -= 0.05;
  }
  // After 3 s, nearly 19 time constants of the 1 Hz filter, the rate has settled.
  EXPECT_NEAR(gap.gap_error_rate_mps(), 0.5, 1e-6);
  const double p_term = 0.5 * *gap.gap_error_m();
  EXPECT_NEAR(gap.Reference(1.0), 1.0 - p_term - 0.1 * 0.5, 1e-6);
}

TEST(GapController, AStepInTheReferenceDoesNotKick) {
  GapController gap;
  gap.OnGap(1.2, 1.2, 0.0, 0.0);
  gap.OnGap(1.2, 1.8, 0.1, 0.0);  // the reference widens at once; the gap has not moved
  EXPECT_EQ(gap.gap_error_rate_mps(), 0.0);
  EXPECT_NEAR(gap.Reference(1.0), 1.0 - 0.5 * 0.6, 1e-12);
}

TEST(GapController, AConstantTimeGapGrowsWithSpeed) {
  GapControllerParams p;
  p.time_gap_s = 0.5;
  const GapController gap(p);
  EXPECT_DOUBLE_EQ(gap.GapReference(0.6, 0.0), 0.6);
  EXPECT_DOUBLE_EQ(gap.GapReference(0.6, 1.2), 1.2);
  EXPECT_DOUBLE_EQ(GapController().GapReference(0.6, 1.2), 0.6);
}

// A follower whose speed tracks its reference with a 0.3 s lag, behind a leader at 1 m/s,
// starting 0.4 m too far back: the gap settles on the reference without closing in below it.
TEST(GapController, ClosedLoopSettlesOnTheReferenceGap) {
  GapController gap;
  const double dt = 0.01;
  double leader_x = 1.6;
  double x = 0.0;
  double v = 1.0;
  double closest = 10.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    if (k % 10 == 0) {  // the lidar's 10 Hz
      gap.OnGap(leader_x - x, 1.2, t, 0.0);
    }
    const double ref = gap.Reference(1.0);
    v += dt / 0.3 * (ref - v);
    x += v * dt;
    leader_x += 1.0 * dt;
    closest = std::min(closest, leader_x - x);
  }
  EXPECT_NEAR(leader_x - x, 1.2, 0.005);
  EXPECT_GT(closest, 1.15);
}

}  // namespace
}  // namespace cyclops::control
