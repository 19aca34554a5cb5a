#pragma once

// Total-least-squares line through 2-D points: the line minimising the orthogonal distances,
// from the points' second moments (the normal is the covariance's smallest eigenvector).

#include <span>

#include "cyclops/common/geometry.hpp"
#include "cyclops/perception/lidar_types.hpp"

namespace cyclops::perception {

struct LineFit {
  Vec2 centroid;
  Vec2 direction;  // unit, along the line
  Vec2 normal;     // unit, direction rotated +90 degrees
  double rms_m = 0.0;
  int points = 0;

  // Signed orthogonal distance of p (positive on the normal's side).
  double Distance(Vec2 p) const { return normal.Dot(p - centroid); }
  // p's foot on the line.
  Vec2 Project(Vec2 p) const { return centroid + direction.Dot(p - centroid) * direction; }
};

// Fits points[first, end); needs at least two distinct points (else direction = x axis).
LineFit FitLine(std::span<const ScanPoint> points, int first, int end);

}  // namespace cyclops::perception
