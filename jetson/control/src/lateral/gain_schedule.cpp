#include "cyclops/control/lateral/gain_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace cyclops::control {

Result<GainSchedule> GainSchedule::Create(std::vector<Point> points) {
  if (points.empty()) {
    return Status(StatusCode::kInvalidArgument, "a gain schedule needs at least one point");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].speed_mps) || !std::isfinite(points[i].gain)) {
      return Status(StatusCode::kInvalidArgument,
                    "gain schedule point " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && !(points[i].speed_mps > points[i - 1].speed_mps)) {
      return Status(StatusCode::kInvalidArgument,
                    "gain schedule speeds must increase (point " + std::to_string(i) + ")");
    }
  }
  return GainSchedule(std::move(points));
}

GainSchedule GainSchedule::Constant(double gain) {
  return GainSchedule({{0.0, gain}});
}

double GainSchedule::At(double speed_mps) const {
  if (speed_mps <= points_.front().speed_mps) {
    return points_.front().gain;
  }
  if (speed_mps >= points_.back().speed_mps) {
    return points_.back().gain;
  }
  const auto upper = std::upper_bound(points_.begin(), points_.end(), speed_mps,
                                      [](double v, const Point& p) { return v < p.speed_mps; });
  const Point& b = *upper;
  const Point& a = *(upper - 1);
  const double f = (speed_mps - a.speed_mps) / (b.speed_mps - a.speed_mps);
  return a.gain + f * (b.gain - a.gain);
}

}  // namespace cyclops::control
