#include "cyclops/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <tuple>

#include "cyclops/comms/opencr_link.hpp"
#include "cyclops/interfaces/truck_geometry.hpp"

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

// The Jetson lets a configuration raise V_r^max up to the firmware speed loop's own limit; the
// two tiers keep separate tables, so this is where they are held to agree.
TEST(World, TheHighestReferenceTheJetsonAllowsIsTheFirmwaresDefaultSpeedLimit) {
  EXPECT_DOUBLE_EQ(PlatoonLimits::kHighestReferenceMps,
                   static_cast<double>(fw::Params{}.speed_max_mps));
}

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

// A 0.3 x 0.2 m box centred `ahead_m` in front of a truck's lidar, square to its heading.
Box2 BoxAhead(const SimTruck& truck, double ahead_m) {
  const Pose2 lidar = truck.LidarPose();
  return {lidar.position + ahead_m * UnitVector(lidar.heading_rad), lidar.heading_rad, 0.3, 0.2};
}

// The first beam (straight ahead) of the last scan completed in the next `ms` steps.
std::pair<float, float> StraightAheadAfter(World& world, std::size_t truck, int ms) {
  world.truck(truck).TakeScans();
  for (int k = 0; k < ms; ++k) {
    world.Step();
  }
  const auto scans = world.truck(truck).TakeScans();
  EXPECT_FALSE(scans.empty());
  if (scans.empty()) {
    return {NAN, NAN};
  }
  return {scans.back().ranges_m[0], scans.back().true_ranges_m[0]};
}

TEST(World, EveryLidarSeesAnActiveObstacleAndNoneAnInactiveOne) {
  World world(Track("oval", {KTrackOval()}), {OnTheOval(0, 4.0), OnTheOval(1, 0.5)}, 5);
  // One ahead of each truck, on the bottom straight; the follower's is short of the leader.
  const std::size_t ahead_of_leader = world.AddObstacle(BoxAhead(world.truck(0), 1.0), 0.2);
  const std::size_t ahead_of_follower = world.AddObstacle(BoxAhead(world.truck(1), 1.5), 0.2);
  ASSERT_EQ(world.obstacles().size(), 2u);

  // The near face: the centre's distance less half the box's length.
  auto [range, truth] = StraightAheadAfter(world, 0, 250);
  EXPECT_NEAR(truth, 0.85, 1e-6);
  EXPECT_NEAR(range, 0.85, 0.05);
  std::tie(range, truth) = StraightAheadAfter(world, 1, 250);
  EXPECT_NEAR(truth, 1.35, 1e-6);
  EXPECT_NEAR(range, 1.35, 0.05);

  world.SetObstacleActive(ahead_of_follower, false);
  EXPECT_EQ(world.ActiveObstacles().size(), 1u);
  std::tie(range, truth) = StraightAheadAfter(world, 1, 250);
  // Through where it stood, to the leader's trailer.
  const SimTruck& leader = world.truck(0);
  const double to_leader =
      (leader.body().TrailerRearFaceCentre(leader.state()) - world.truck(1).LidarPose().position)
          .Norm();
  EXPECT_GT(to_leader, 1.6);
  EXPECT_NEAR(truth, to_leader, 1e-6);
  world.SetObstacleActive(ahead_of_leader, false);
  std::tie(range, truth) = StraightAheadAfter(world, 0, 250);
  EXPECT_TRUE(std::isnan(truth)) << truth;
  EXPECT_TRUE(std::isnan(range)) << range;
  EXPECT_TRUE(world.ActiveObstacles().empty());

  world.SetObstacleActive(ahead_of_follower, true);
  std::tie(range, truth) = StraightAheadAfter(world, 1, 250);
  EXPECT_NEAR(truth, 1.35, 1e-6);
}

TEST(World, ATruckDrivenIntoAnObstacleHasCollidedWithIt) {
  World world(Track("oval", {KTrackOval()}), {OnTheOval(0, 0.5)}, 1);
  world.AddObstacle(BoxAhead(world.truck(0), 1.0), 0.2);
  // Under the truck but switched off: not there.
  const std::size_t off = world.AddObstacle(BoxAhead(world.truck(0), -0.2), 0.2);
  world.SetObstacleActive(off, false);
  EXPECT_TRUE(world.ObstacleCollisions().empty());

  Driver driver(world.truck(0), world.clock());
  int hit_ms = -1;
  for (int ms = 0; ms < 5000 && hit_ms < 0; ++ms) {
    driver.Poll(0.8f, 0.0f);
    world.Step();
    if (!world.ObstacleCollisions().empty()) {
      hit_ms = ms;
    }
  }
  ASSERT_GE(hit_ms, 0);
  EXPECT_EQ(world.ObstacleCollisions(), std::vector<std::size_t>{0});
  // Reported as the bumper reaches the near face, not before (within a step's travel).
  const SimTruck& truck = world.truck(0);
  const Box2 tractor = truck.body().TractorBox(truck.state());
  const Box2& obstacle = world.obstacles()[0].footprint;
  const Vec2 ahead = UnitVector(obstacle.heading_rad);
  const double bumper_m = tractor.centre.Dot(ahead) + 0.5 * tractor.length_m;
  const double near_face_m = obstacle.centre.Dot(ahead) - 0.5 * obstacle.length_m;
  EXPECT_NEAR(bumper_m, near_face_m, 0.002);

  world.SetObstacleActive(off, true);
  EXPECT_EQ(world.ObstacleCollisions(), std::vector<std::size_t>{0});
}

TEST(World, CamerasSeeActiveObstaclesAsGreyBoxesOnTheFloor) {
  World world(Track("oval", {KTrackOval()}), {OnTheOval(0, 0.5)}, 1);
  const Box2 footprint{{2.0, -0.3}, 0.1, 0.3, 0.2};
  const std::size_t k = world.AddObstacle(footprint, 0.25);
  world.AddObstacle({{4.0, -0.3}, 0.0, 0.3, 0.2}, 0.1);
  world.SetObstacleActive(k, false);
  std::vector<SceneBox> boxes;
  world.AppendObstacleSceneBoxes(boxes);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(boxes[0].centre.x_m, 4.0);

  const SceneBox box = ObstacleSceneBox({footprint, 0.25, true});
  EXPECT_DOUBLE_EQ(box.centre.x_m, 2.0);
  EXPECT_DOUBLE_EQ(box.centre.y_m, -0.3);
  EXPECT_DOUBLE_EQ(box.heading_rad, 0.1);
  EXPECT_DOUBLE_EQ(box.length_m, 0.3);
  EXPECT_DOUBLE_EQ(box.width_m, 0.2);
  EXPECT_DOUBLE_EQ(box.bottom_m, 0.0);
  EXPECT_DOUBLE_EQ(box.top_m, 0.25);
  EXPECT_DOUBLE_EQ(box.level_dn, kObstacleLevelDn);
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
