#pragma once

// A gain scheduled on speed: a table of (speed, gain) points, linear between them and held
// constant beyond the ends.

#include <string>
#include <utility>
#include <vector>

#include "cyclops/common/status.hpp"

namespace cyclops::control {

class GainSchedule {
 public:
  struct Point {
    double speed_mps;
    double gain;
  };

  // Needs at least one point, speeds strictly increasing, finite gains.
  static Result<GainSchedule> Create(std::vector<Point> points);
  // A single constant gain.
  static GainSchedule Constant(double gain);

  double At(double speed_mps) const;
  const std::vector<Point>& points() const { return points_; }

 private:
  explicit GainSchedule(std::vector<Point> points) : points_(std::move(points)) {}
  std::vector<Point> points_;
};

}  // namespace cyclops::control
