#include "cyclops/fw/steering_map.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace cyclops::fw {
namespace {

constexpr float kDeg = std::numbers::pi_v<float> / 180.0f;

SteeringMap Original() {
  return SteeringMap(1480.0f, 12.0f / kDeg, 1200.0f, 1800.0f, 1000.0f);
}

TEST(SteeringMap, TwelveMicrosecondsPerDegreeAboutTheCentre) {
  SteeringMap map = Original();
  EXPECT_EQ(map.Step(10.0f * kDeg, 0.01f), 1600);
  EXPECT_EQ(map.Step(-5.0f * kDeg, 0.01f), 1420);
  EXPECT_EQ(map.Step(0.0f, 0.01f), 1480);
}

TEST(SteeringMap, LimitsAreAsymmetricAboutTheCentre) {
  SteeringMap map = Original();
  EXPECT_EQ(map.Step(1.0f, 0.01f), 1800);
  EXPECT_NEAR(map.angle_rad(), 320.0f / 12.0f * kDeg, 1e-4f);  // +26.7 deg
  EXPECT_EQ(map.Step(-1.0f, 0.01f), 1200);
  EXPECT_NEAR(map.angle_rad(), -280.0f / 12.0f * kDeg, 1e-4f);  // -23.3 deg
}

TEST(SteeringMap, SlewRateBoundsEachStep) {
  SteeringMap map(1480.0f, 12.0f / kDeg, 1200.0f, 1800.0f, 2.0f);  // 2 rad/s
  map.Step(0.3f, 0.01f);
  EXPECT_NEAR(map.angle_rad(), 0.02f, 1e-6f);
  for (int i = 0; i < 100; ++i) {
    map.Step(0.3f, 0.01f);
  }
  EXPECT_NEAR(map.angle_rad(), 0.3f, 1e-6f);
}

TEST(SteeringMap, AReversedServoUsesANegativeScale) {
  SteeringMap map(1500.0f, -600.0f, 1200.0f, 1800.0f, 1000.0f);
  EXPECT_EQ(map.Step(0.1f, 0.01f), 1440);
  EXPECT_NEAR(map.max_angle_rad(), 0.5f, 1e-6f);
}

TEST(SteeringMap, ConfigureKeepsTheAppliedAngle) {
  SteeringMap map = Original();
  map.Step(0.1f, 0.01f);
  map.Configure(1480.0f, 12.0f / kDeg, 1200.0f, 1800.0f, 1.0f);
  EXPECT_NEAR(map.angle_rad(), 0.1f, 1e-6f);
}

}  // namespace
}  // namespace cyclops::fw
