#pragma once

// The lock-step world: every truck's firmware, plant, body and lidar advance together in fixed
// steps of simulated time, deterministic for a seed. Whatever drives the trucks (the truck
// stacks, a scenario, a test) runs between steps on each truck's link().

#include <cstdint>
#include <memory>
#include <vector>

#include "cyclops/sim/sim_clock.hpp"
#include "cyclops/sim/sim_truck.hpp"
#include "cyclops/sim/track.hpp"

namespace cyclops::sim {

// Whether two oriented boxes overlap (separating-axis test).
bool Overlap(const Box2& a, const Box2& b);

class World {
 public:
  static constexpr std::uint64_t kStepUs = 1000;  // 1 kHz: the firmware's poll and the RK4 step

  World(Track track, const std::vector<TruckSpec>& trucks, std::uint64_t seed);

  void Step();
  const SimClock& clock() const { return clock_; }
  double time_s() const { return clock_.seconds(); }
  const Track& track() const { return track_; }
  std::size_t size() const { return trucks_.size(); }
  SimTruck& truck(std::size_t i) { return *trucks_[i]; }
  const SimTruck& truck(std::size_t i) const { return *trucks_[i]; }
  // Pairs of trucks whose bodies touch now.
  std::vector<std::pair<std::size_t, std::size_t>> Collisions() const;

 private:
  Track track_;
  SimClock clock_;
  std::vector<std::unique_ptr<SimTruck>> trucks_;
  std::vector<Segment2> obstacles_;
};

}  // namespace cyclops::sim
