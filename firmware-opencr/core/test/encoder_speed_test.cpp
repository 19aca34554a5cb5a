#include "cyclops/fw/encoder_speed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cyclops::fw {
namespace {

constexpr float kMetresPerCount = std::numbers::pi_v<float> * 0.085f / 60.0f;

// Drives the estimator with ideal edges of a wheel at constant speed, ticking every 10 ms.
float SettledSpeed(float speed_mps, float seconds) {
  EncoderSpeed estimator(60.0f, 0.085f, 10.0f, 0.25f);
  const double edge_period_us = static_cast<double>(kMetresPerCount / speed_mps) * 1e6;
  const auto end_us = static_cast<std::uint64_t>(seconds * 1e6f);
  for (std::uint64_t now = 10'000; now <= end_us; now += 10'000) {
    const auto edges =
        static_cast<std::int32_t>(std::floor(static_cast<double>(now) / edge_period_us));
    const hal::EncoderReading r{edges, static_cast<std::uint64_t>(edges * edge_period_us)};
    estimator.Update(r, now, 0.01f);
  }
  return estimator.speed_mps();
}

TEST(EncoderSpeed, MeasuresConstantSpeedsFromEdgeTiming) {
  for (float v : {0.1f, 0.5f, 1.0f, 1.5f}) {
    EXPECT_NEAR(SettledSpeed(v, 2.0f), v, 0.002f * v + 1e-3f) << v;
  }
}

TEST(EncoderSpeed, ReadsNegativeSpeedWhenCountingDown) {
  EncoderSpeed estimator(60.0f, 0.085f, 50.0f, 0.25f);
  for (int tick = 1; tick <= 100; ++tick) {
    const std::uint64_t now = static_cast<std::uint64_t>(tick) * 10'000;
    estimator.Update({-tick * 2, now}, now, 0.01f);  // 2 counts per 10 ms backwards
  }
  EXPECT_NEAR(estimator.speed_mps(), -2.0f * kMetresPerCount / 0.01f, 1e-3f);
}

TEST(EncoderSpeed, FallsToZeroAfterTheTimeoutWhenEdgesStop) {
  EncoderSpeed estimator(60.0f, 0.085f, 1000.0f, 0.25f);
  std::uint64_t now = 0;
  for (int tick = 1; tick <= 50; ++tick) {
    now = static_cast<std::uint64_t>(tick) * 10'000;
    estimator.Update({tick * 2, now}, now, 0.01f);
  }
  const float moving = estimator.speed_mps();
  EXPECT_GT(moving, 0.5f);
  // Stopped: after 50 ms the bound (one count per 50 ms) already pulls the estimate down...
  estimator.Update({100, now}, now + 50'000, 0.01f);
  EXPECT_LT(estimator.speed_mps(), kMetresPerCount / 0.05f + 1e-3f);
  // ...and past the zero-speed timeout it reads zero.
  estimator.Update({100, now}, now + 260'000, 0.01f);
  EXPECT_EQ(estimator.speed_mps(), 0.0f);
}

TEST(EncoderSpeed, LowPassHasTheDocumentedTimeConstant) {
  // One tick of 1/(2 pi f_c) seconds moves a step 1 - 1/e of the way.
  const float cutoff_hz = 2.0f;
  const float tau_s = 1.0f / (2.0f * std::numbers::pi_v<float> * cutoff_hz);
  EncoderSpeed estimator(60.0f, 0.085f, cutoff_hz, 10.0f);
  estimator.Update({1, 1000}, 1000, tau_s);  // first edge: no speed yet
  const std::uint64_t span_us = 10'000;
  estimator.Update({2, 1000 + span_us}, 1000 + span_us, tau_s);
  const float raw = kMetresPerCount / 0.01f;
  EXPECT_NEAR(estimator.speed_mps(), raw * (1.0f - std::exp(-1.0f)), 1e-3f);
}

}  // namespace
}  // namespace cyclops::fw
