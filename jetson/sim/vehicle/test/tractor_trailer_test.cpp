#include "cyclops/sim/tractor_trailer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "plant.hpp"

namespace cyclops::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// Drives at a constant speed and steering for `seconds`; returns every state.
std::vector<TractorTrailerState> Drive(const TractorTrailer& truck, double v, double steering,
                                       double seconds, double dt = 1e-3) {
  std::vector<TractorTrailerState> states{{}};
  for (int i = 0; i < static_cast<int>(seconds / dt); ++i) {
    states.push_back(truck.Step(states.back(), v, steering, dt));
  }
  return states;
}

// Radius of the circle through the points of the last full revolution.
double CircleRadius(const std::vector<Vec2>& points) {
  Vec2 mean;
  for (const Vec2& p : points) {
    mean = mean + (1.0 / static_cast<double>(points.size())) * p;
  }
  double r = 0.0;
  for (const Vec2& p : points) {
    r += (p - mean).Norm() / static_cast<double>(points.size());
  }
  return r;
}

TEST(TractorTrailer, AConstantSteeringAngleGivesTheAnalyticTurningRadius) {
  const TractorTrailer truck({});
  for (const double steering : {0.1, 0.25, 0.4}) {
    const double expected = truck.geometry().wheelbase_m / std::tan(steering);
    const double v = 0.8;
    const double revolution_s = 2.0 * kPi * expected / v;
    const auto states = Drive(truck, v, steering, 3.0 * revolution_s);
    std::vector<Vec2> last;
    for (std::size_t i = states.size() - static_cast<std::size_t>(revolution_s / 1e-3);
         i < states.size(); ++i) {
      last.push_back(states[i].rear_axle);
    }
    EXPECT_NEAR(CircleRadius(last), expected, 0.01 * expected) << "steering " << steering;
  }
}

TEST(TractorTrailer, SteadyArticulationAndOffTrackingMatchTheClosedForm) {
  const TractorTrailerGeometry g;
  const TractorTrailer truck(g);
  for (const double steering : {0.1, 0.25, 0.4}) {
    const double r0 = g.wheelbase_m / std::tan(steering);
    const double a = g.hitch_offset_m / r0;
    const double phi = std::atan(a) + std::asin(g.trailer_length_m / (r0 * std::sqrt(1.0 + a * a)));
    const auto states = Drive(truck, 0.8, steering, 40.0);
    EXPECT_NEAR(states.back().articulation_rad(), phi, 0.01 * phi) << "steering " << steering;
    // The trailer axle runs on a smaller circle (off-tracking): sqrt(R0^2 + M^2 - L1^2).
    const double trailer_r = std::sqrt(r0 * r0 + g.hitch_offset_m * g.hitch_offset_m -
                                       g.trailer_length_m * g.trailer_length_m);
    std::vector<Vec2> trailer;
    const double revolution_s = 2.0 * kPi * r0 / 0.8;
    for (std::size_t i = states.size() - static_cast<std::size_t>(revolution_s / 1e-3);
         i < states.size(); ++i) {
      trailer.push_back(truck.TrailerAxle(states[i]));
    }
    EXPECT_NEAR(CircleRadius(trailer), trailer_r, 0.01 * trailer_r) << "steering " << steering;
  }
}

TEST(TractorTrailer, TheTrailerStraightensBehindAStraightTractor) {
  const TractorTrailer truck({});
  TractorTrailerState s;
  s.trailer_heading_rad = 0.3;
  for (int i = 0; i < 10'000; ++i) {
    s = truck.Step(s, 1.0, 0.0, 1e-3);
  }
  EXPECT_NEAR(s.articulation_rad(), 0.0, 1e-5);
  EXPECT_NEAR(s.tractor_heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(s.rear_axle.x_m, 10.0, 1e-9);
}

TEST(TractorTrailer, Rk4ConvergesAtFourthOrder) {
  const TractorTrailer truck({});
  auto end = [&](double dt) { return Drive(truck, 1.0, 0.35, 2.0, dt).back(); };
  const TractorTrailerState coarse = end(0.02);
  const TractorTrailerState fine = end(0.01);
  const TractorTrailerState reference = end(0.0005);
  const double e_coarse = std::fabs(coarse.trailer_heading_rad - reference.trailer_heading_rad);
  const double e_fine = std::fabs(fine.trailer_heading_rad - reference.trailer_heading_rad);
  EXPECT_GT(e_coarse / e_fine, 12.0);  // ~16 for fourth order
}

TEST(TractorTrailer, TheRigIsAboutOnePointTwoMetresLong) {
  const TractorTrailer truck({});
  const TractorTrailerState s;
  const double length = (truck.TractorFront(s) - truck.TrailerRearFaceCentre(s)).Norm();
  EXPECT_NEAR(length, 1.23, 0.02);  // a builder's measurement of the Tamiya rig (reference §4.4)
  EXPECT_TRUE(truck.TrailerBox(s).Contains(truck.TrailerRearFaceCentre(s) + Vec2{0.001, 0.0}));
  EXPECT_FALSE(truck.TrailerBox(s).Contains(truck.TrailerRearFaceCentre(s) - Vec2{0.001, 0.0}));
}

// The actuators: a constant ESC pulse settles at the truck's f(p), paper Table II.
TEST(Plant, AConstantPulseSettlesAtTheMotorMap) {
  struct Truck {
    float a, b, c;
  };
  for (const Truck& t :
       {Truck{-1.1446e-5f, 0.048278f, -47.94f}, Truck{-2.0975e-5f, 0.08152f, -76.87f},
        Truck{-1.0444e-5f, 0.043253f, -42.3682f}}) {
    for (const int pulse : {1650, 1700, 1800}) {
      fw::sim::Plant plant(fw::sim::Plant::Defaults(t.a, t.b, t.c));
      plant.esc().SetPulseUs(static_cast<std::uint16_t>(pulse));
      for (std::uint64_t us = 1000; us <= 5'000'000; us += 1000) {
        plant.Advance(us);
      }
      const double p = pulse;
      const double expected =
          (static_cast<double>(t.a) * p + static_cast<double>(t.b)) * p + static_cast<double>(t.c);
      EXPECT_NEAR(static_cast<double>(plant.speed_mps()), expected, 1e-4 * expected) << pulse;
    }
  }
}

TEST(Plant, TheDeadBandAndNeutralStandStill) {
  fw::sim::Plant plant(fw::sim::Plant::Defaults(-1.1446e-5f, 0.048278f, -47.94f));
  plant.esc().SetPulseUs(1580);  // below p(0) = 1599.7 us: f(p) < 0
  for (std::uint64_t us = 1000; us <= 2'000'000; us += 1000) {
    plant.Advance(us);
  }
  EXPECT_EQ(plant.speed_mps(), 0.0f);
  EXPECT_EQ(plant.Read().count, 0);
}

TEST(Plant, TheServoFollowsWithLagAndRateLimit) {
  fw::sim::Plant plant(fw::sim::Plant::Defaults(-1.1446e-5f, 0.048278f, -47.94f));
  plant.servo().SetPulseUs(1480 + 200);  // 200 us / (687.5 us/rad) = 0.291 rad
  plant.Advance(10'000);
  EXPECT_NEAR(plant.steering_rad(), 6.0 * 0.01, 1e-4);  // rate-limited at first
  for (std::uint64_t us = 20'000; us <= 1'000'000; us += 10'000) {
    plant.Advance(us);
  }
  EXPECT_NEAR(plant.steering_rad(), 200.0 / (12.0 * 180.0 / kPi), 1e-3);
}

TEST(Plant, TheEncoderCountsFrontWheelDistance) {
  fw::sim::Plant plant(fw::sim::Plant::Defaults(-1.1446e-5f, 0.048278f, -47.94f));
  plant.esc().SetPulseUs(1694);  // ~1 m/s
  double rear_axle_m = 0.0;
  for (std::uint64_t us = 1000; us <= 4'000'000; us += 1000) {
    plant.Advance(us);
    rear_axle_m += static_cast<double>(plant.speed_mps()) * 1e-3;
  }
  const double metres_per_count = kPi * 0.085 / 60.0;
  EXPECT_NEAR(plant.Read().count, rear_axle_m / metres_per_count, 2.0);
  EXPECT_LE(plant.Read().last_edge_us, 4'000'000u);
}

}  // namespace
}  // namespace cyclops::sim
