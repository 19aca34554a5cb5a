#pragma once

// The lock-step runner (ARCHITECTURE.md 5, level 2): the world at 1 kHz with every truck's
// real firmware core, and beside each its real truck stack, fed by the simulator's
// perception, talking to its firmware over the in-memory cable and to the others through the
// platoon network model; the control centre follows the scenario's schedule; faults switch on
// and off at their times. Deterministic for a seed.
//
// Perception (the scenario's `perception.mode`): `sensors` runs the real lane detector, camera
// health and lidar tracker on each truck's rendered frames and simulated scans, as
// cyclops-truck does; `ground_truth` feeds the stack the simulator's truth at the rates and
// instants the sensors would give it (lane at the control rate, trailer gap at each completed
// lidar revolution): much faster, for controller studies and sweeps.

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
