#include "cyclops/perception/line_fit.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace cyclops::perception {

LineFit FitLine(std::span<const ScanPoint> points, int first, int end) {
  LineFit fit;
  fit.points = end - first;
  if (fit.points <= 0) {
    fit.direction = {1.0, 0.0};
    fit.normal = {0.0, 1.0};
    return fit;
  }
  // Moments about the first point: the absolute coordinates (metres from the truck) would
  // cancel most of the digits of a centimetre-thin face's spread.
  const Vec2 ref = points[static_cast<std::size_t>(first)].position;
  double sx = 0.0;
  double sy = 0.0;
  double sxx = 0.0;
  double sxy = 0.0;
  double syy = 0.0;
  for (int i = first; i < end; ++i) {
    const Vec2 d = points[static_cast<std::size_t>(i)].position - ref;
    sx += d.x_m;
    sy += d.y_m;
    sxx += d.x_m * d.x_m;
    sxy += d.x_m * d.y_m;
    syy += d.y_m * d.y_m;
  }
  const double n = static_cast<double>(fit.points);
  const double mx = sx / n;
  const double my = sy / n;
  fit.centroid = ref + Vec2{mx, my};
  Eigen::Matrix2d cov;
  cov(0, 0) = sxx / n - mx * mx;
  cov(0, 1) = sxy / n - mx * my;
  cov(1, 0) = cov(0, 1);
  cov(1, 1) = syy / n - my * my;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver;
  solver.computeDirect(cov);
  // Eigenvalues ascending: the first eigenvector is the normal, the second the direction.
  const Eigen::Vector2d dir = solver.eigenvectors().col(1);
  const double norm = std::hypot(dir(0), dir(1));
  if (!(norm > 0.0) || !std::isfinite(norm)) {
    fit.direction = {1.0, 0.0};
  } else {
    fit.direction = {dir(0) / norm, dir(1) / norm};
  }
  fit.normal = {-fit.direction.y_m, fit.direction.x_m};
  fit.rms_m = std::sqrt(std::max(solver.eigenvalues()(0), 0.0));
  return fit;
}

}  // namespace cyclops::perception
