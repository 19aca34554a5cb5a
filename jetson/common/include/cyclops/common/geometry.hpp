#pragma once

// Plane geometry in SI units: metres and radians, x forward/east, y left/north, angles
// counter-clockwise.

#include <cmath>
#include <numbers>

namespace cyclops {

struct Vec2 {
  double x_m = 0.0;
  double y_m = 0.0;

  friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x_m + b.x_m, a.y_m + b.y_m}; }
  friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x_m - b.x_m, a.y_m - b.y_m}; }
  friend Vec2 operator*(double k, Vec2 a) { return {k * a.x_m, k * a.y_m}; }
  double Dot(Vec2 o) const { return x_m * o.x_m + y_m * o.y_m; }
  double Cross(Vec2 o) const { return x_m * o.y_m - y_m * o.x_m; }
  double Norm() const { return std::hypot(x_m, y_m); }
};

inline Vec2 UnitVector(double heading_rad) {
  return {std::cos(heading_rad), std::sin(heading_rad)};
}

// The left normal of a heading.
inline Vec2 LeftNormal(double heading_rad) {
  return {-std::sin(heading_rad), std::cos(heading_rad)};
}

struct Pose2 {
  Vec2 position;
  double heading_rad = 0.0;
};

// An angle folded into (-pi, pi].
inline double WrapAngle(double angle_rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle_rad + std::numbers::pi, kTwoPi);
  if (a <= 0.0) {
    a += kTwoPi;
  }
  return a - std::numbers::pi;
}

}  // namespace cyclops
