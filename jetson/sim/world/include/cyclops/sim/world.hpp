#pragma once

// The lock-step world: every truck's firmware, plant, body and lidar advance together in fixed
// steps of simulated time, deterministic for a seed. Whatever drives the trucks (the truck
// stacks, a scenario, a test) runs between steps on each truck's link(). Static obstacles
// (boxes on the floor) can be added and switched on and off between steps.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cyclops/sim/sim_clock.hpp"
#include "cyclops/sim/sim_truck.hpp"
#include "cyclops/sim/track.hpp"

namespace cyclops::sim {

// Whether two oriented boxes overlap (separating-axis test).
bool Overlap(const Box2& a, const Box2& b);

// A box standing on the floor, such as something fallen on the road: while active, every lidar
// and camera sees it and a truck touching it has collided.
struct StaticObstacle {
  Box2 footprint;
  double height_m = 0.0;
  bool active = true;
};

// Grey, so that a lane detector or a test cannot take it for a white trailer (230 DN) or for
// the floor (85 DN).
inline constexpr double kObstacleLevelDn = 150.0;

// The obstacle as a camera sees it: an upright box from the floor to its height.
SceneBox ObstacleSceneBox(const StaticObstacle& obstacle);

class World {
 public:
  static constexpr std::uint64_t kStepUs = 1000;  // 1 kHz: the firmware's poll and the RK4 step

  World(Track track, const std::vector<TruckSpec>& trucks, std::uint64_t seed);

  void Step();
  // What truck `i`'s lidar can hit now: every other truck, its own trailer (the lidar sits in
  // its own cabin) and the active obstacles.
  void AppendSeenBy(std::size_t i, std::vector<Segment2>& out) const;
  const SimClock& clock() const { return clock_; }
  double time_s() const { return clock_.seconds(); }
  const Track& track() const { return track_; }
  std::size_t size() const { return trucks_.size(); }
  SimTruck& truck(std::size_t i) { return *trucks_[i]; }
  const SimTruck& truck(std::size_t i) const { return *trucks_[i]; }
  // Pairs of trucks whose bodies touch now.
  std::vector<std::pair<std::size_t, std::size_t>> Collisions() const;

  // A static obstacle, active at once (the lidars see it from the next step); returns its index.
  std::size_t AddObstacle(const Box2& footprint, double height_m);
  // Obstacle `k` (an index AddObstacle returned) appears or disappears at once.
  void SetObstacleActive(std::size_t k, bool active);
  // Every obstacle added, active or not, in the order added.
  std::span<const StaticObstacle> obstacles() const { return static_obstacles_; }
  // The footprints of the active obstacles.
  std::vector<Box2> ActiveObstacles() const;
  // The active obstacles as the cameras see them.
  void AppendObstacleSceneBoxes(std::vector<SceneBox>& out) const;
  // Trucks (indices, ascending, each once) whose tractor or trailer touches an active obstacle.
  std::vector<std::size_t> ObstacleCollisions() const;

 private:
  void RebuildObstacleOutlines();

  Track track_;
  SimClock clock_;
  std::vector<std::unique_ptr<SimTruck>> trucks_;
  std::vector<Segment2> obstacles_;  // what one truck's lidar casts against, rebuilt per truck
  std::vector<StaticObstacle> static_obstacles_;
  // The active obstacles' edges, kept between steps: they change only when one is switched.
  std::vector<Segment2> static_outlines_;
};

}  // namespace cyclops::sim
