// The robot's angle convention, resampling onto the grid, and revolution assembly.

#include "cyclops/drivers/rplidar_revolution.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cyclops::drivers {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

TEST(RplidarAngles, ClockwiseDeviceAnglesBecomeCounterClockwiseRobotAngles) {
  RevolutionGrid forward;  // the device's 0 straight ahead
  forward.mounting_yaw_rad = 0.0;
  EXPECT_NEAR(RobotAngleRad(forward, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(RobotAngleRad(forward, 10.0), -10.0 * kDeg, 1e-12);  // clockwise: to the right
  EXPECT_NEAR(RobotAngleRad(forward, 270.0), 90.0 * kDeg, 1e-12);  // a quarter turn left
}

TEST(RplidarAngles, TheTrucksMountingTurnsTheDeviceHalfATurn) {
  const RevolutionGrid trucks;                            // yaw pi: the device's 0 points backwards
  EXPECT_NEAR(RobotAngleRad(trucks, 180.0), 0.0, 1e-12);  // straight ahead
  EXPECT_NEAR(RobotAngleRad(trucks, 90.0), 90.0 * kDeg, 1e-12);    // left
  EXPECT_NEAR(RobotAngleRad(trucks, 270.0), -90.0 * kDeg, 1e-12);  // right
  EXPECT_NEAR(RobotAngleRad(trucks, 0.0), -kPi, 1e-12);            // behind: beam 0
  EXPECT_NEAR(RobotAngleRad(trucks, 359.9), -kPi + 0.1 * kDeg, 1e-9);
}

TEST(RplidarAngles, GridValidationNamesTheField) {
  RevolutionGrid grid;
  EXPECT_TRUE(Validate(grid).ok());
  EXPECT_EQ(BeamCount(grid), 1600u);
  grid.angle_increment_rad = 0.0;
  EXPECT_NE(Validate(grid).message().find("angle_increment_rad"), std::string::npos);
  grid = {};
  grid.min_range_m = 30.0;
  EXPECT_NE(Validate(grid).message().find("min_range_m"), std::string::npos);
  grid = {};
  grid.mounting_yaw_rad = std::nan("");
  EXPECT_FALSE(Validate(grid).ok());
}

std::vector<GridSample> Uniform(std::size_t n, double offset_rad, float range_m) {
  std::vector<GridSample> samples;
  for (std::size_t i = 0; i < n; ++i) {
    samples.push_back(
        {-kPi + offset_rad + 2.0 * kPi * static_cast<double>(i) / static_cast<double>(n), range_m});
  }
  return samples;
}

TEST(RplidarResample, OneSampleABeamLandsOnItsBeam) {
  const RevolutionGrid grid;
  auto samples = Uniform(1600, 0.05 * kDeg, 2.0F);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    samples[i].range_m = static_cast<float>(i);
  }
  std::reverse(samples.begin(), samples.end());  // the device sweeps the other way
  const std::vector<float> ranges = Resample(samples, grid);
  ASSERT_EQ(ranges.size(), 1600u);
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    ASSERT_EQ(ranges[i], static_cast<float>(i)) << i;
  }
}

TEST(RplidarResample, SparseSamplesFillTheBeamsBetweenThem) {
  const RevolutionGrid grid;  // 1600 beams
  auto samples = Uniform(800, 0.1 * kDeg, 3.0F);
  const std::vector<float> ranges = Resample(samples, grid);
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    ASSERT_EQ(ranges[i], 3.0F) << i;
  }
}

TEST(RplidarResample, AGapStaysEmptyAndNoReturnStaysNaN) {
  const RevolutionGrid grid;
  auto all = Uniform(1600, 0.0, 2.0F);
  std::vector<GridSample> samples;
  for (const GridSample& s : all) {
    const double deg = s.angle_rad / kDeg;
    if (deg > 10.0 && deg < 20.0) {
      continue;  // a lost capsule's worth
    }
    samples.push_back(s);
    if (deg > -30.0 && deg < -20.0) {
      samples.back().range_m = std::nanf("");
    }
  }
  const std::vector<float> ranges = Resample(samples, grid);
  auto beam = [&](double deg) {
    return ranges[static_cast<std::size_t>(
        std::lround((deg * kDeg + kPi) / grid.angle_increment_rad))];
  };
  EXPECT_TRUE(std::isnan(beam(15.0)));
  EXPECT_TRUE(std::isnan(beam(10.5)));
  EXPECT_EQ(beam(9.0), 2.0F);
  EXPECT_EQ(beam(21.0), 2.0F);
  EXPECT_TRUE(std::isnan(beam(-25.0)));
  EXPECT_EQ(beam(-35.0), 2.0F);
}

TEST(RplidarResample, TheSeamBetweenTheLastAndFirstBeamWraps) {
  RevolutionGrid grid;
  grid.angle_increment_rad = 90.0 * kDeg;  // 4 beams: -180, -90, 0, 90
  std::vector<GridSample> samples = {
      {kPi - 1.0 * kDeg, 5.0F}, {-90.0 * kDeg, 1.0F}, {0.0, 2.0F}, {90.0 * kDeg, 3.0F}};
  const std::vector<float> ranges = Resample(samples, grid);
  ASSERT_EQ(ranges.size(), 4u);
  EXPECT_EQ(ranges[0], 5.0F);  // 179 degrees is 1 degree from -180
  EXPECT_EQ(ranges[1], 1.0F);
}

rplidar::Measurement M(double deg, double mm, bool start = false, std::uint8_t quality = 20) {
  return {deg, mm, quality, start};
}

TEST(RplidarAssembler, RevolutionsRunFromStartToStartStampedWhenTheNextOneStarts) {
  RevolutionGrid grid;
  grid.angle_increment_rad = 1.0 * kDeg;
  RevolutionAssembler a(grid);
  const TimePoint t0{std::chrono::seconds(5)};
  auto at = [&](int ms) { return t0 + std::chrono::milliseconds(ms); };
  EXPECT_FALSE(a.Add(M(300, 1000), at(0)));  // before the first start: a partial turn
  EXPECT_FALSE(a.Add(M(0.5, 1000, true), at(10)));
  for (int deg = 1; deg < 360; ++deg) {
    const double mm = deg == 180 ? 500.0 : deg == 90 ? 30000.0 : deg == 270 ? 100.0 : 2000.0;
    ASSERT_FALSE(a.Add(M(deg + 0.3, mm, false, deg == 100 ? 0 : 20), at(10 + deg / 4)));
  }
  const std::optional<RplidarRevolution> r = a.Add(M(0.4, 1000, true), at(110));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->stamp, at(110));
  EXPECT_EQ(r->measurements, 360u);
  EXPECT_EQ(r->returns, 360u - 3u);  // too far, too near, no quality
  ASSERT_EQ(r->ranges_m.size(), 360u);
  auto beam = [&](double robot_deg) {
    return r->ranges_m[static_cast<std::size_t>(std::lround(robot_deg + 180.0)) % 360];
  };
  EXPECT_NEAR(beam(0.0), 0.5F, 1e-6);    // device 180.3: straight ahead, within half a beam
  EXPECT_TRUE(std::isnan(beam(90.0)));   // device 90.3: 30 m, past max_range
  EXPECT_TRUE(std::isnan(beam(-90.0)));  // device 270.3: 0.1 m, inside min_range
  EXPECT_TRUE(std::isnan(beam(80.0)));   // device 100.3: quality 0
  EXPECT_NEAR(beam(45.0), 2.0F, 1e-6);
}

TEST(RplidarAssembler, ResetDropsTheRevolutionInProgress) {
  RevolutionGrid grid;
  grid.angle_increment_rad = 10.0 * kDeg;
  RevolutionAssembler a(grid);
  const TimePoint t{};
  (void)a.Add(M(0, 1000, true), t);
  (void)a.Add(M(90, 1000), t);
  a.Reset();
  EXPECT_FALSE(a.Add(M(0, 1000, true), t));  // the start after a reset completes nothing
}

}  // namespace
}  // namespace cyclops::drivers
