#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cyclops/perception/lane_gate.hpp"
#include "cyclops/perception/line_fit.hpp"
#include "cyclops/perception/track_filter.hpp"

namespace cyclops::perception {
namespace {

TEST(PathOffset, StraightPathIsTheLateralCoordinate) {
  EXPECT_DOUBLE_EQ(PathOffset(1.0, 0.12, 0.0), 0.12);
  EXPECT_DOUBLE_EQ(PathOffset(3.0, -0.3, 0.0), -0.3);
}

TEST(PathOffset, PointsOnTheArcHaveNoOffset) {
  for (const double kappa : {0.5, -0.5, 2.0}) {
    const double radius = 1.0 / kappa;
    for (const double s : {0.2, 0.6, 1.0}) {
      const double x = radius * std::sin(s * kappa);
      const double y = radius * (1.0 - std::cos(s * kappa));
      EXPECT_NEAR(PathOffset(x, y, kappa), 0.0, 1e-12) << kappa << " " << s;
      // 0.1 m to the left of the arc along its normal.
      const double xl = x - 0.1 * std::sin(s * kappa);
      const double yl = y + 0.1 * std::cos(s * kappa);
      EXPECT_NEAR(PathOffset(xl, yl, kappa), 0.1, 1e-12) << kappa << " " << s;
    }
  }
}

TEST(FitLine, RecoversALineExactly) {
  std::vector<ScanPoint> points;
  for (int i = 0; i < 20; ++i) {
    const double t = 0.01 * i;
    points.push_back({{1.5 + 0.3 * t, -0.2 + t}, 1.5, i, i});
  }
  const LineFit fit = FitLine(points, 0, 20);
  const double n = std::hypot(0.3, 1.0);
  EXPECT_NEAR(std::fabs(fit.direction.x_m), 0.3 / n, 1e-12);
  EXPECT_NEAR(std::fabs(fit.direction.y_m), 1.0 / n, 1e-12);
  EXPECT_NEAR(fit.rms_m, 0.0, 1e-7);
  for (const ScanPoint& p : points) {
    EXPECT_NEAR(fit.Distance(p.position), 0.0, 1e-12);
  }
}

TEST(ConstantVelocityFilter, ConvergesOnARamp) {
  ConstantVelocityFilter f;
  f.Reset(1.0, 1e-4, 1.0);
  double truth = 1.0;
  for (int k = 1; k <= 50; ++k) {
    f.Predict(0.1, 0.5);
    truth -= 0.03;  // closing at 0.3 m/s
    f.Correct(truth, 1e-6);
  }
  EXPECT_NEAR(f.position(), truth, 1e-3);
  EXPECT_NEAR(f.rate(), -0.3, 1e-2);
  EXPECT_GT(f.position_variance(), 0.0);
}

TEST(ConstantVelocityFilter, PredictionGrowsTheVariance) {
  ConstantVelocityFilter f;
  f.Reset(0.0, 1e-4, 1e-2);
  const double before = f.position_variance();
  f.Predict(0.5, 1.0);
  EXPECT_GT(f.position_variance(), before);
  f.Predict(0.0, 1.0);  // no time, no change
  f.Predict(-1.0, 1.0);
  EXPECT_NEAR(f.position(), 0.0, 1e-15);
}

}  // namespace
}  // namespace cyclops::perception
