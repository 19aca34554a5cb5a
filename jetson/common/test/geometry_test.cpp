#include "cyclops/common/geometry.hpp"

#include <gtest/gtest.h>

namespace cyclops {
namespace {

TEST(Geometry, WrapsAnglesIntoMinusPiToPi) {
  EXPECT_NEAR(WrapAngle(3.0 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapAngle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(WrapAngle(-7.0), -7.0 + 2.0 * std::numbers::pi, 1e-12);
}

TEST(Geometry, TheLeftNormalIsAQuarterTurn) {
  const Vec2 n = LeftNormal(0.3);
  EXPECT_NEAR(n.Dot(UnitVector(0.3)), 0.0, 1e-15);
  EXPECT_NEAR(UnitVector(0.3).Cross(n), 1.0, 1e-15);
}

}  // namespace
}  // namespace cyclops
