#include "cyclops/perception/swept_path.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "cyclops/perception/lane_gate.hpp"

namespace cyclops::perception {
namespace {

// Arc length along the arc of curvature k from the origin (tangent to x) to the foot of the
// point: the angle about the arc's centre (0, 1/k) over k, without a 1/k singularity.
double ArcLength(double x_m, double y_m, double k) {
  if (std::fabs(k) < 1e-9) {
    return x_m;
  }
  return std::atan2(x_m * k, 1.0 - y_m * k) / k;
}

}  // namespace

std::optional<PathObstacle> NearestInSweptPath(std::span<const ScanPoint> points,
                                               double path_curvature_per_m,
                                               const TruckGeometry& geometry,
                                               const SweptPathParams& params) {
  const double k = path_curvature_per_m;
  const double off_tracking =
      0.5 * geometry.trailer_length_m * geometry.trailer_length_m * std::fabs(k);
  const double outer = 0.5 * geometry.tractor_width_m + params.margin_m;
  const double inner = outer + off_tracking;
  // The inside of a left bend (k > 0) is its left.
  const double left_limit = k >= 0.0 ? inner : outer;
  const double right_limit = k >= 0.0 ? outer : inner;
  // A handful of returns at most pass; reused storage is not worth a member for it.
  std::vector<PathObstacle> inside;
  for (const ScanPoint& p : points) {
    const double x = p.position.x_m;
    const double y = p.position.y_m;
    const double s = ArcLength(x, y, k) - geometry.lidar_forward_m;
    if (s <= 0.0 || s > params.max_distance_m) {
      continue;
    }
    const double offset = PathOffset(x, y, k);
    if (offset <= left_limit && offset >= -right_limit) {
      inside.push_back({s, offset});
    }
  }
  const auto n = static_cast<std::size_t>(std::max(params.min_points, 1));
  if (inside.size() < n) {
    return std::nullopt;
  }
  std::nth_element(
      inside.begin(), inside.begin() + static_cast<std::ptrdiff_t>(n - 1), inside.end(),
      [](const PathObstacle& a, const PathObstacle& b) { return a.distance_m < b.distance_m; });
  return inside[n - 1];
}

}  // namespace cyclops::perception

namespace cyclops::perception {
namespace {

using P = SweptPathParams;

// The tractor's half width, the trailer's length and the lidar's place are the truck's
// geometry, not tunables of this search: they are not rows.
const ParamSpec<P> kRows[] = {
    {"margin_m", [](P& p) -> double& { return p.margin_m; }, "m", 0.0, 1.0,
     "added to the tractor's half width either side"},
    {"max_distance_m", [](P& p) -> double& { return p.max_distance_m; }, "m", 0.0, 50.0,
     "farther returns are not looked at", 1.0, ParamBounds::kOpenMin},
    {"min_points", [](P& p) -> int& { return p.min_points; }, "", 1.0, 1000.0,
     "the nearest obstacle is the n-th nearest return in the path"},
};

const ParamTable<P> kTable{"swept_path", kRows};

}  // namespace

const ParamTable<SweptPathParams>& SweptPathParamTable() {
  return kTable;
}

}  // namespace cyclops::perception
