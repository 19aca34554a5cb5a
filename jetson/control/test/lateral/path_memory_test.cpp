#include "cyclops/control/lateral/path_memory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cyclops::control {
namespace {

constexpr double kWheelbaseM = 0.31;
constexpr double kPreviewM = 1.34;
constexpr double kRadiusM = 5.425;  // the K-Track's outer lane

// A road of one straight and one left arc, or one arc and one straight: arc length s from its
// start, the join at s = 0.
struct Road {
  bool arc_first = false;
  double Curvature(double s) const { return (s < 0.0) == arc_first ? 1.0 / kRadiusM : 0.0; }
  // Pose of the centre line at s (the join at the origin, heading 0 there).
  void At(double s, double& x, double& y, double& heading) const {
    const double k = Curvature(s);
    if (k == 0.0) {
      x = s;
      y = 0.0;
      heading = 0.0;
    } else {
      heading = s * k;
      x = std::sin(heading) / k;
      y = (1.0 - std::cos(heading)) / k;
    }
  }
  // The lateral offset (left positive) of a point from the centre line, near arc length s.
  double Offset(double px, double py, double s) const {
    double best = 1e9;
    double offset = 0.0;
    for (double t = s - 0.6; t <= s + 0.6; t += 0.0005) {
      double x, y, h;
      At(t, x, y, h);
      const double d = std::hypot(px - x, py - y);
      if (d < best) {
        best = d;
        offset = -std::sin(h) * (px - x) + std::cos(h) * (py - y);
      }
    }
    return offset;
  }
};

// Drives the memory along the road's centre line from s0 to s1, one lane estimate per 5 cm
// (30 Hz at 1.5 m/s), as the truck's camera sees the road: offset and heading at the preview
// point, the curvature there.
void DriveAlong(const Road& road, PathMemory& memory, double s0, double s1) {
  const double step = 0.05;
  for (double s = s0; s < s1; s += step) {
    double x, y, h;
    road.At(s, x, y, h);
    const double px = x + kPreviewM * std::cos(h);
    const double py = y + kPreviewM * std::sin(h);
    // The preview point lies about kPreviewM further on along the road.
    const double e = road.Offset(px, py, s + kPreviewM);
    double cx, cy, ch;
    road.At(s + kPreviewM, cx, cy, ch);
    memory.OnLane(kPreviewM, e, h - ch, road.Curvature(s + kPreviewM), s);
    memory.Advance(step, std::atan(kWheelbaseM * road.Curvature(s + 0.5 * step)));
  }
}

// The farthest the rear axle strays from the centre line as it rolls `distance_m` on from s,
// steered by the stop path as the firmware steers by it (interpolated by wheel distance, the
// last angle holding), starting on the centre line.
double StrayOnPath(const Road& road, const std::vector<double>& path, double step, double s,
                   double distance_m) {
  double x, y, h;
  road.At(s, x, y, h);
  const double start_steer = std::atan(kWheelbaseM * road.Curvature(s));
  double worst = 0.0;
  double wheel = 0.0;
  for (double d = 0.0; d < distance_m; d += 0.005) {
    const double u = wheel / step;
    const auto k = static_cast<std::size_t>(u);
    double steer = path.back();
    if (k < path.size()) {
      const double from = k == 0 ? start_steer : path[k - 1];
      steer = from + (u - static_cast<double>(k)) * (path[k] - from);
    }
    h += 0.005 * std::tan(steer) / kWheelbaseM;
    x += 0.005 * std::cos(h);
    y += 0.005 * std::sin(h);
    wheel += 0.005 / std::cos(steer);
    worst = std::max(worst, std::fabs(road.Offset(x, y, s + d)));
  }
  return worst;
}

double StrayOnStopPath(const Road& road, const PathMemory& memory, double s, double distance_m) {
  return StrayOnPath(road, memory.StopPath(), memory.params().plan_step_m, s, distance_m);
}

TEST(PathMemory, KnowsNothingUntilItHasSeenTheLane) {
  PathMemory memory;
  EXPECT_FALSE(memory.known());
  EXPECT_TRUE(memory.StopPath().empty());
}

TEST(PathMemory, OnAnArcItSteersTheArcsCurvature) {
  const Road road{true};
  PathMemory memory;
  DriveAlong(road, memory, -12.0, -4.0);
  ASSERT_TRUE(memory.known());
  const double expected = std::atan(kWheelbaseM / kRadiusM);
  EXPECT_NEAR(memory.Steer(), expected, 0.002);
  for (const double steer : memory.StopPath()) {
    EXPECT_NEAR(steer, expected, 0.003);
  }
  EXPECT_EQ(memory.StopPath().size(), memory.params().plan_points);
}

// One angle held into the straight after a bend (or into a bend after a straight) takes a truck
// coasting 1.3 m some 8 cm off the centre line, across its lane's edge; the stop path keeps it
// within a few centimetres wherever on the join the stop begins (the worst, 2.3 cm, when it
// begins on the join itself, where the angle in force is the one side's and the path the
// other's).
TEST(PathMemory, HoldingOneAngleAcrossTheJoinLeavesTheLane) {
  const Road road{true};
  const double arc = std::atan(kWheelbaseM / kRadiusM);
  EXPECT_GT(StrayOnPath(road, {arc}, 0.2, -0.2, 1.3), 0.085);  // a wheel over the edge
}

TEST(PathMemory, TheStopPathFollowsTheRoadAcrossTheJoinOfABendAndAStraight) {
  for (const bool arc_first : {true, false}) {
    for (double at = -1.4; at <= 0.2; at += 0.2) {
      const Road road{arc_first};
      PathMemory memory;
      DriveAlong(road, memory, at - 6.0, at);
      EXPECT_LT(StrayOnStopPath(road, memory, at, 1.3), 0.03)
          << (arc_first ? "bend, then straight" : "straight, then bend") << ", stop at " << at;
    }
  }
}

TEST(PathMemory, ForgetsWhatAFrozenCameraShowedAfterTheFreeze) {
  const Road road{false};
  PathMemory memory;
  DriveAlong(road, memory, -6.0, -3.0);
  const double before = memory.Steer();
  // Frames repeated from s = -3 on: the lane seems to move with the truck, drifting left.
  for (int k = 0; k < 6; ++k) {
    memory.OnLane(kPreviewM, -0.02 * k, 0.0, 0.0, 100.0 + k);
    memory.Advance(0.05, 0.0);
  }
  memory.ForgetSince(99.0);
  EXPECT_NEAR(memory.Steer(), before, 0.01);
}

TEST(PathMemory, PointsFarBehindTheTruckAreForgotten) {
  const Road road{false};
  PathMemory memory;
  DriveAlong(road, memory, -8.0, -6.0);
  // Drives on blind for 3 m: everything it saw is behind it now.
  for (int k = 0; k < 60; ++k) {
    memory.Advance(0.05, 0.0);
  }
  EXPECT_FALSE(memory.known());
}

}  // namespace
}  // namespace cyclops::control

namespace cyclops::control {
namespace {

// A truck driving `offset_m` to the left of the centre line, parallel to it, across the join of
// a bend and a straight: once its preview point has passed where its axle is, the memory knows
// the axle's offset to the millimetre, on the join too (where carrying the preview's view back
// along the curvature it sees there is centimetres wrong).
TEST(PathMemory, KnowsTheRearAxlesOffsetWhereItHasDrivenOverWhatItSaw) {
  for (const bool arc_first : {true, false}) {
    for (const double offset_m : {-0.04, 0.0, 0.025}) {
      const Road road{arc_first};
      PathMemory memory;
      EXPECT_FALSE(memory.OffsetHere().has_value());
      const double step = 0.05;
      for (double s = -4.0; s < 2.0; s += step) {
        double x, y, h;
        road.At(s, x, y, h);
        x -= offset_m * std::sin(h);
        y += offset_m * std::cos(h);
        const double px = x + kPreviewM * std::cos(h);
        const double py = y + kPreviewM * std::sin(h);
        const double e = road.Offset(px, py, s + kPreviewM);
        double cx, cy, ch;
        road.At(s + kPreviewM, cx, cy, ch);
        memory.OnLane(kPreviewM, e, h - ch, road.Curvature(s + kPreviewM), s);
        if (s > -4.0 + kPreviewM + 0.1) {
          const std::optional<double> here = memory.OffsetHere();
          ASSERT_TRUE(here.has_value()) << "at " << s;
          EXPECT_NEAR(*here, offset_m, 0.002)
              << (arc_first ? "bend, then straight" : "straight, then bend") << " at " << s;
        }
        const double k = road.Curvature(s + 0.5 * step);
        // Parallel to the centre line: a shorter, tighter arc on the inside of a bend.
        memory.Advance(step * (1.0 - k * offset_m),
                       std::atan(kWheelbaseM * k / (1.0 - k * offset_m)));
      }
    }
  }
}

}  // namespace
}  // namespace cyclops::control
