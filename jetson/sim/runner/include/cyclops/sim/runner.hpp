#pragma once

// The lock-step runner (ARCHITECTURE.md 5, level 2): the world at 1 kHz with every truck's
// real firmware core, and beside each its real truck stack, fed by the simulator's
// perception, talking to its firmware over the in-memory cable and to the others through the
// platoon network model; the control centre follows the scenario's schedule; faults switch on
// and off at their times. Deterministic for a seed.
//
// Perception: until the lane detector and lidar tracker land, the stack gets ground-truth
// estimates at the rates and instants the real sensors would give them (lane at the control
// rate, trailer gap at each completed lidar revolution).

#include <functional>
#include <memory>

#include "cyclops/sim/run_record.hpp"
#include "cyclops/sim/scenario.hpp"

namespace cyclops::sim {

struct RunOptions {
  // Called about once per simulated second with the simulated time done so far.
  std::function<void(double sim_s, double total_s)> progress;
};

Result<RunRecord> RunScenario(const Scenario& scenario, const RunOptions& options = {});

}  // namespace cyclops::sim
