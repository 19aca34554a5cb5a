#pragma once

// The scenario's faults acting on the world, step by step: the schedule told where every truck
// has got to, then what it puts in force applied to the obstacles, the platoon network and the
// firmware links. A Jetson crash and restart is reported, not applied: the truck programs are
// the caller's. What the faults do to the sensors is SensorFaults'.

#include <cstddef>
#include <vector>

#include "cyclops/sim/fault_schedule.hpp"
#include "cyclops/sim/platoon_network.hpp"
#include "cyclops/sim/scenario.hpp"
#include "cyclops/sim/track.hpp"
#include "cyclops/sim/world.hpp"

namespace cyclops::sim {

// What became of a truck's program in a step.
enum class ProcessChange { kNone, kCrashed, kRestarted };

class FaultDriver {
 public:
  // The scenario must outlive the driver.
  FaultDriver(const Scenario& scenario, const Road& road, const Lane& lane);

  // Puts in force what the schedule says for `t_s`; returns each truck's process change.
  const std::vector<ProcessChange>& Step(double t_s, World& world, PlatoonNetwork& network);

  const FaultState& state() const { return schedule_.state(); }
  const FaultSchedule& schedule() const { return schedule_; }

 private:
  // Each truck's arc length along the road, for faults and obstacles placed by position.
  void TrackProgress(const World& world);

  const Road& road_;
  FaultSchedule schedule_;
  std::vector<TruckProgress> progress_;
  std::vector<ArcLengthUnwrapper> unwrappers_;
  std::vector<bool> crashed_;
  std::vector<ProcessChange> changes_;
};

}  // namespace cyclops::sim
