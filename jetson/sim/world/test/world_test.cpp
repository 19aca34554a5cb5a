#include "cyclops/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "cyclops/comms/opencr_link.hpp"

namespace cyclops::sim {
namespace {

// A truck placed on the K-Track's outer lane at arc length `s`.
TruckSpec OnTheOval(std::uint32_t id, double s) {
  TruckSpec spec = TruckSpec::ForTruck(id, "truck" + std::to_string(id));
  const Road oval = KTrackOval();
  const Pose2 p = oval.PoseAt(s);
  spec.start.rear_axle = oval.PointAt(s, -0.175);
  spec.start.tractor_heading_rad = p.heading_rad;
  spec.start.trailer_heading_rad = p.heading_rad;
  return spec;
}

// The Jetson side of one truck for a test: the real link, driving a constant setpoint.
struct Driver {
  Driver(SimTruck& truck, const SimClock& clock) : link(truck.link(), clock) {}
  void Poll(float speed, float steering) {
    if (link.state() == comms::LinkState::kConnected && !armed) {
      armed = link.Arm();
    }
    link.SetDriveSetpoint(speed, steering);
    link.Poll();
  }
  comms::OpencrLink link;
  bool armed = false;
};

TEST(World, TheRealFirmwareDrivesTheTruckAtTheCommandedSpeed) {
  World world(Track("oval", {KTrackOval()}), {OnTheOval(0, 0.5)}, 1);
  Driver driver(world.truck(0), world.clock());
  const Vec2 start = world.truck(0).state().rear_axle;
  int armed_at_ms = -1;
  for (int ms = 0; ms < 5000; ++ms) {
    driver.Poll(0.8f, 0.0f);
    world.Step();
    if (armed_at_ms < 0 && driver.armed) {
      armed_at_ms = ms;
    }
  }
  ASSERT_GE(armed_at_ms, 0);
  ASSERT_EQ(driver.link.state(), comms::LinkState::kConnected);
  EXPECT_EQ(world.truck(0).firmware().gate().mode(), cyclops_link_Mode_MODE_ARMED);
  EXPECT_NEAR(world.truck(0).plant().speed_mps(), 0.8f, 0.02f);
  // The firmware's encoder estimate agrees with the plant.
  EXPECT_NEAR(world.truck(0).firmware().speed_mps(), 0.8f, 0.03f);
  // Straight ahead on the bottom straight. The FF+PI step overshoots about as much as it lags,
  // so the distance is close to the commanded speed times the time since arming.
  const double travelled = world.truck(0).state().rear_axle.x_m - start.x_m;
  const double ideal = 0.8 * (5.0 - armed_at_ms * 1e-3);
  EXPECT_NEAR(travelled, ideal, 0.15) << "armed at " << armed_at_ms << " ms";
  EXPECT_NEAR(world.truck(0).state().rear_axle.y_m, start.y_m, 1e-6);
}

TEST(World, ASteeringCommandTurnsTheTruckThroughTheServo) {
  World world(Track("oval", {KTrackOval()}), {OnTheOval(0, 0.5)}, 1);
  Driver driver(world.truck(0), world.clock());
  for (int ms = 0; ms < 4000; ++ms) {
    driver.Poll(0.6f, 0.2f);
    world.Step();
  }
  // 0.2 rad through the servo (1480 us + 12 us/deg): the plant's angle, then a circle.
  EXPECT_NEAR(world.truck(0).plant().steering_rad(), 0.2f, 0.002f);
  EXPECT_GT(world.truck(0).state().tractor_heading_rad, 0.5);
}

TEST(World, AFollowersLidarSeesTheLeadersTrailer) {
  // The leader 1.6 m ahead (rear axle to rear axle) on the same straight.
  World world(Track("oval", {KTrackOval()}), {OnTheOval(0, 2.1), OnTheOval(1, 0.5)}, 3);
  for (int ms = 0; ms < 250; ++ms) {
    world.Step();
  }
  const SimTruck& leader = world.truck(0);
  const SimTruck& follower = world.truck(1);
  const auto scans = world.truck(1).TakeScans();
  ASSERT_FALSE(scans.empty());
  const LidarScan& scan = scans.back();
  // Straight ahead: the leader's rear face, at the distance the geometry gives.
  const double expected =
      (leader.body().TrailerRearFaceCentre(leader.state()) - follower.LidarPose().position).Norm();
  EXPECT_NEAR(scan.true_ranges_m[0], expected, 1e-6);
  EXPECT_NEAR(scan.ranges_m[0], expected, 0.05);
  // Straight behind: its own trailer, inside its trailer box.
  EXPECT_LT(scan.true_ranges_m[scan.ranges_m.size() / 2], 1.0);
  EXPECT_TRUE(world.Collisions().empty());
}

TEST(World, DetectsACollision) {
  World world(Track("oval", {KTrackOval()}), {OnTheOval(0, 1.0), OnTheOval(1, 0.5)}, 3);
  EXPECT_EQ(world.Collisions().size(), 1u);  // 0.5 m apart: tractor inside the trailer
}

TEST(World, TheSameSeedGivesTheSameRun) {
  auto run = [] {
    World world(Track("oval", {KTrackOval()}), {OnTheOval(0, 2.1), OnTheOval(1, 0.5)}, 42);
    Driver a(world.truck(0), world.clock());
    Driver b(world.truck(1), world.clock());
    std::vector<float> ranges;
    for (int ms = 0; ms < 2000; ++ms) {
      a.Poll(0.8f, 0.0f);
      b.Poll(0.8f, 0.0f);
      world.Step();
      for (const LidarScan& s : world.truck(1).TakeScans()) {
        ranges.push_back(s.ranges_m[0]);
      }
    }
    ranges.push_back(static_cast<float>(world.truck(1).state().rear_axle.x_m));
    return ranges;
  };
  const auto first = run();
  const auto second = run();
  ASSERT_EQ(first.size(), second.size());
  EXPECT_EQ(std::memcmp(first.data(), second.data(), first.size() * sizeof(float)), 0);
}

}  // namespace
}  // namespace cyclops::sim
