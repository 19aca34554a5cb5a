#include "cyclops/perception/lane_gate.hpp"

#include <algorithm>
#include <cmath>

namespace cyclops::perception {

double PathOffset(double x_m, double y_m, double curvature_per_m) {
  // The arc's centre is (0, 1/k). A point at offset e (towards the centre for e/k > 0) is
  // |1/k - e| from it: k e^2 - 2 e + q = 0 with q = 2 y - k (x^2 + y^2). The root that is y for
  // k = 0, written without dividing by k: e = q / (1 + sqrt(1 - k q)).
  const double k = curvature_per_m;
  const double q = 2.0 * y_m - k * (x_m * x_m + y_m * y_m);
  // 1 - k q < 0 only beyond the arc's centre, where "offset" means nothing useful: the
  // clamp gives the distance to the centre side, which is outside any lane gate anyway.
  return q / (1.0 + std::sqrt(std::max(1.0 - k * q, 0.0)));
}

}  // namespace cyclops::perception
