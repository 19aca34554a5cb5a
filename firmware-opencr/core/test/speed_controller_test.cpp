#include "cyclops/fw/speed_controller.hpp"

#include <gtest/gtest.h>

namespace cyclops::fw {
namespace {

constexpr SpeedController::Gains kPaper{1.0f, 0.8f, 2.0f, 0.0001f, 2.0f};

TEST(SpeedController, FirstStepIsFeedForwardPlusProportionalPlusOneIntegralStep) {
  SpeedController c(kPaper);
  const SpeedLoopTerms& t = c.Step(1.0f, 0.25f, 0.01f);
  EXPECT_FLOAT_EQ(t.ff_mps, 1.0f);
  EXPECT_FLOAT_EQ(t.p_mps, 0.8f * 0.75f);
  EXPECT_FLOAT_EQ(t.i_mps, 2.0f * 0.75f * 0.01f);
  EXPECT_FLOAT_EQ(t.aw_mps, 0.0f);
  EXPECT_FLOAT_EQ(t.command_mps, t.unsaturated_mps);
}

TEST(SpeedController, SaturatesToZeroAndTheMaximum) {
  SpeedController c(kPaper);
  EXPECT_FLOAT_EQ(c.Step(1.9f, 0.0f, 0.01f).command_mps, 2.0f);
  c.Reset();
  EXPECT_FLOAT_EQ(c.Step(0.0f, 1.0f, 0.01f).command_mps, 0.0f);
}

TEST(SpeedController, AntiWindupActsFromTheNextStep) {
  SpeedController c({1.0f, 0.8f, 2.0f, 0.5f, 2.0f});
  const SpeedLoopTerms first = c.Step(1.9f, 0.0f, 0.01f);  // u = 1.9 + 1.52 + 0.038 -> excess
  const float excess = first.command_mps - first.unsaturated_mps;
  EXPECT_LT(excess, 0.0f);
  EXPECT_FLOAT_EQ(first.aw_mps, 0.0f);
  const SpeedLoopTerms second = c.Step(1.9f, 0.0f, 0.01f);
  EXPECT_FLOAT_EQ(second.aw_mps, 0.5f * excess);
}

TEST(SpeedController, ResetClearsTheSums) {
  SpeedController c({1.0f, 0.8f, 2.0f, 0.5f, 2.0f});
  for (int i = 0; i < 10; ++i) {
    c.Step(1.9f, 0.0f, 0.01f);
  }
  c.Reset();
  const SpeedLoopTerms& t = c.Step(1.0f, 1.0f, 0.01f);
  EXPECT_FLOAT_EQ(t.i_mps, 0.0f);
  EXPECT_FLOAT_EQ(t.aw_mps, 0.0f);
}

TEST(SpeedController, IntegralRemovesSteadyStateErrorOnALaggyPlant) {
  // A plant that only reaches 80 % of the command: FF alone leaves 20 % error, the integral
  // closes it.
  SpeedController c(kPaper);
  float speed = 0.0f;
  const float dt = 0.01f;
  for (int i = 0; i < 2000; ++i) {
    const float u = c.Step(1.0f, speed, dt).command_mps;
    speed += (0.8f * u - speed) * dt / 0.2f;
  }
  EXPECT_NEAR(speed, 1.0f, 0.01f);
}

}  // namespace
}  // namespace cyclops::fw
