#include "cyclops/control/lateral/trailer_follow.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cyclops::control {
namespace {

TEST(TrailerFollow, AFaceStraightAheadSteersStraight) {
  TrailerFollow tf;
  EXPECT_EQ(tf.Update({1.0, 0.0, 0.0}, 0.05).steer_rad, 0.0);
}

TEST(TrailerFollow, AFaceToTheLeftSteersLeftAlongTheArcThroughIt) {
  TrailerFollow tf;
  const TrailerFollowOutput out = tf.Update({1.0, 0.05, 0.0}, 1.0);
  const double x = 1.3;
  EXPECT_GT(out.steer_rad, 0.0);
  EXPECT_NEAR(out.steer_rad, std::atan(0.31 * 2.0 * 0.05 / (x * x + 0.05 * 0.05)), 1e-12);
  EXPECT_DOUBLE_EQ(out.aim_lateral_m, 0.05);
  EXPECT_LT(tf.Update({1.0, -0.05, 0.0}, 1.0).steer_rad, 0.0);
}

TEST(TrailerFollow, NoOffTrackingOnAStraight) {
  EXPECT_EQ(TrailerFollow::OffTracking(0.0, {}), 0.0);
}

TEST(TrailerFollow, TheTrailerCutsTheCornerByThePythagoreanRadii) {
  const TruckGeometry p;
  const double r = 5.25;
  const double face_radius = std::sqrt(r * r + 0.03 * 0.03 - 0.64 * 0.64 + 0.20 * 0.20);
  const double left = TrailerFollow::OffTracking(1.0 / r, p);
  EXPECT_NEAR(left, r - face_radius, 1e-12);
  EXPECT_NEAR(left, 0.035, 0.001);
  // Toward the inside: left of the path in a left turn, right of it in a right turn.
  EXPECT_GT(left, 0.0);
  EXPECT_DOUBLE_EQ(TrailerFollow::OffTracking(-1.0 / r, p), -left);
  // Tighter turns cut more.
  EXPECT_GT(TrailerFollow::OffTracking(1.0 / 2.0, p), left);
}

TEST(TrailerFollow, InALeftTurnTheAimPointMovesOutToTheRight) {
  TrailerFollow tf;
  const TrailerFollowOutput out = tf.Update({1.0, 0.10, 1.0 / 5.25}, 0.05);
  EXPECT_NEAR(out.offtracking_m, TrailerFollow::OffTracking(1.0 / 5.25, tf.geometry()), 1e-15);
  EXPECT_NEAR(out.aim_lateral_m, 0.10 - out.offtracking_m, 1e-15);
  EXPECT_LT(out.aim_lateral_m, 0.10);
  TrailerFollow right;
  EXPECT_GT(right.Update({1.0, -0.10, -1.0 / 5.25}, 0.05).aim_lateral_m, -0.10);
}

TEST(TrailerFollow, LimitsAngleAndRate) {
  TrailerFollow tf;  // 3 rad/s, 0.5 rad
  EXPECT_NEAR(tf.Update({0.0, 0.5, 0.0}, 0.02).steer_rad, 0.06, 1e-12);
  EXPECT_NEAR(tf.Update({0.0, 0.5, 0.0}, 0.02).steer_rad, 0.12, 1e-12);
  for (int k = 0; k < 50; ++k) {
    tf.Update({0.0, 0.5, 0.0}, 0.02);
  }
  EXPECT_DOUBLE_EQ(tf.steer_rad(), 0.5);
  EXPECT_NEAR(tf.Update({0.0, -0.5, 0.0}, 0.02).steer_rad, 0.44, 1e-12);
}

TEST(TrailerFollow, ResetMakesTheHandOverBumpless) {
  TrailerFollow tf;
  tf.Reset(0.2);  // lane keeping's last angle
  EXPECT_NEAR(tf.Update({1.0, 0.0, 0.0}, 0.02).steer_rad, 0.2 - 0.06, 1e-12);
  tf.Reset(-0.1);
  EXPECT_DOUBLE_EQ(tf.steer_rad(), -0.1);
  EXPECT_NEAR(tf.Update({1.0, 0.0, 0.0}, 0.02).steer_rad, -0.1 + 0.06, 1e-12);
}

// The preceding truck drives its rear axle around a left circle of 5.25 m at 0.8 m/s, its
// trailer settled in the steady turn; the follower (a kinematic bicycle, wheelbase 0.31 m, at
// 0.8 m/s) sees the trailer's face in its own frame every 50 ms. Returns the least and the
// most distance of the follower's rear axle from the preceding tractor's circle over the last
// 20 s of 60.
struct Band {
  double least_m = 1e9;
  double most_m = 0.0;
};

Band SteadyStateError(bool give_curvature) {
  const TruckGeometry p;
  TrailerFollow tf({}, p);
  constexpr double kR = 5.25;
  constexpr double kV = 0.8;
  constexpr double kDt = 0.05;
  constexpr int kSubsteps = 10;
  const double trailer_axle_radius = std::sqrt(kR * kR + p.hitch_offset_m * p.hitch_offset_m -
                                               p.trailer_length_m * p.trailer_length_m);
  // Angles behind the tractor's rear axle, about the centre, of the kingpin, the trailer
  // axle, and the face; each link is tangent at its rear point in the steady turn.
  const double lag_rad = std::atan2(p.hitch_offset_m, kR) +
                         std::atan2(p.trailer_length_m, trailer_axle_radius) +
                         std::atan2(p.trailer_rear_m, trailer_axle_radius);
  const double face_radius = std::hypot(trailer_axle_radius, p.trailer_rear_m);

  // The follower's rear axle starts on the circle, about a metre of gap behind the face.
  double fx = kR;
  double fy = 0.0;
  double heading = std::numbers::pi / 2.0;
  double lead_rad = lag_rad + 1.6 / kR;
  Band band;
  for (int k = 0; k < static_cast<int>(60.0 / kDt); ++k) {
    const double face_rad = lead_rad - lag_rad;
    const double dx = face_radius * std::cos(face_rad) - fx;
    const double dy = face_radius * std::sin(face_rad) - fy;
    const double c = std::cos(heading);
    const double s = std::sin(heading);
    const TrailerFollowInput in{c * dx + s * dy - p.lidar_forward_m, -s * dx + c * dy,
                                give_curvature ? 1.0 / kR : 0.0};
    const double steer = tf.Update(in, kDt).steer_rad;
    for (int i = 0; i < kSubsteps; ++i) {
      constexpr double kH = kDt / kSubsteps;
      fx += kV * std::cos(heading) * kH;
      fy += kV * std::sin(heading) * kH;
      heading += kV / p.wheelbase_m * std::tan(steer) * kH;
    }
    lead_rad += kV / kR * kDt;
    if (k * kDt > 40.0) {
      const double error_m = std::fabs(std::hypot(fx, fy) - kR);
      band.least_m = std::min(band.least_m, error_m);
      band.most_m = std::max(band.most_m, error_m);
    }
  }
  return band;
}

TEST(TrailerFollow, ClosedLoopWithTheCurvatureItStaysOnTheLane) {
  const Band band = SteadyStateError(true);
  EXPECT_LT(band.most_m, 0.01);
}

TEST(TrailerFollow, ClosedLoopWithoutTheCurvatureItCutsTheCornerLikeTheTrailer) {
  const Band band = SteadyStateError(false);
  EXPECT_GT(band.least_m, 0.02);
}

}  // namespace
}  // namespace cyclops::control
