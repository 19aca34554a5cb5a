#include "cyclops/fw/motor_map.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cyclops/fw/params.hpp"

namespace cyclops::fw {
namespace {

MotorMap ForTruck(std::uint32_t truck) {
  const Params p = Params::ForTruck(truck);
  return MotorMap(p.motor_a_mps_per_us2, p.motor_b_mps_per_us, p.motor_c_mps, p.esc_neutral_us,
                  p.esc_max_us);
}

TEST(MotorMap, ReproducesTheOriginalPulsesForTableII) {
  // p(u) from shared/reference/original-implementation.md §4.1 (LV, FV1, FV2 rows).
  struct Row {
    std::uint32_t truck;
    float speed_mps;
    float pulse_us;
  };
  const Row rows[] = {{0, 0.5f, 1644.6f}, {0, 1.0f, 1694.3f}, {0, 2.0f, 1818.2f},
                      {1, 0.5f, 1647.3f}, {1, 1.2f, 1710.4f}, {2, 1.0f, 1702.8f},
                      {2, 2.0f, 1871.6f}};
  for (const Row& r : rows) {
    EXPECT_NEAR(ForTruck(r.truck).PulseUs(r.speed_mps), r.pulse_us, 0.6f)
        << "truck " << r.truck << " at " << r.speed_mps << " m/s";
  }
}

TEST(MotorMap, ForwardOfInverseIsIdentityOverTheDomain) {
  for (std::uint32_t truck = 0; truck < 3; ++truck) {
    const Params p = Params::ForTruck(truck);
    const MotorMap map = ForTruck(truck);
    for (float u = 0.05f; u < map.top_speed_mps(); u += 0.01f) {
      // Through the continuous inverse (no pulse rounding): f(f^-1(u)) = u.
      const float vertex = -p.motor_b_mps_per_us / (2.0f * p.motor_a_mps_per_us2);
      const float pulse = vertex - std::sqrt((map.top_speed_mps() - u) / -p.motor_a_mps_per_us2);
      EXPECT_NEAR(map.SpeedMps(pulse), u, 1e-4f) << "truck " << truck;
      // And, below the ESC limit, the rounded pulse lands within half a microsecond's worth.
      if (u > map.SpeedMps(p.esc_max_us)) {
        continue;
      }
      const float slope = 2.0f * p.motor_a_mps_per_us2 * pulse + p.motor_b_mps_per_us;
      EXPECT_NEAR(map.SpeedMps(map.PulseUs(u)), u, 0.51f * slope + 1e-4f);
    }
  }
}

TEST(MotorMap, NeutralForZeroNegativeAndNotANumber) {
  const MotorMap map = ForTruck(0);
  EXPECT_EQ(map.PulseUs(0.0f), 1500);
  EXPECT_EQ(map.PulseUs(-1.0f), 1500);
  EXPECT_EQ(map.PulseUs(std::nanf("")), 1500);
}

TEST(MotorMap, ClampsAtTheVertexAndTheEscLimit) {
  const MotorMap map = ForTruck(0);  // vertex 2109 us at 2.97 m/s, ESC limit 2000 us
  EXPECT_NEAR(map.top_speed_mps(), 2.97f, 0.01f);
  EXPECT_EQ(map.PulseUs(5.0f), 2000);
  const MotorMap open(-1.1446e-5f, 0.048278f, -47.94f, 1500.0f, 2200.0f);
  EXPECT_EQ(open.PulseUs(5.0f), 2109);
}

TEST(MotorMap, ALinearMapInvertsExactly) {
  const MotorMap linear(0.0f, 0.005f, -8.0f, 1500.0f, 2000.0f);  // 1 m/s at 1800 us
  EXPECT_EQ(linear.PulseUs(1.0f), 1800);
}

}  // namespace
}  // namespace cyclops::fw
