#pragma once

// One lock-step run (runner.hpp): the world, the platoon network, the scenario's faults and
// centre, every truck's program fed its sensors, and the metrics, advanced together 1 ms at a
// time. Each part is its own unit; this is where they meet, in the order a step takes them.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "center_commands.hpp"
#include "cyclops/sim/platoon_network.hpp"
#include "cyclops/sim/run_record.hpp"
#include "cyclops/sim/runner.hpp"
#include "cyclops/sim/scenario.hpp"
#include "cyclops/sim/track.hpp"
#include "cyclops/sim/world.hpp"
#include "fault_driver.hpp"
#include "ground_truth.hpp"
#include "run_metrics.hpp"
#include "run_recordings.hpp"
#include "run_viewer.hpp"
#include "truck_inputs.hpp"

namespace cyclops::sim {

class LockstepRun {
 public:
  // The road and lane must outlive the run (copies of the track's: the world takes the track).
  // A run that cannot start says why in status().
  LockstepRun(const Scenario& scenario, Track track, const Road& road, const Lane& lane,
              const RunOptions& options);

  const Status& status() const { return status_; }

  // Runs the scenario to its end; status() then says whether every recording was written.
  RunRecord Execute(const RunOptions& options);

 private:
  // The step counts, in milliseconds, at which each part acts.
  struct Periods {
    std::int64_t control_ms = 1;
    std::int64_t center_ms = 1;
    std::int64_t sample_ms = 1;
    std::int64_t metrics_ms = 1;
  };
  Periods PeriodsOf() const;

  Status StartStack(std::size_t i);
  Status SetUpCameras();
  // One step at `ms` since the start; false once the scenario says the run is over.
  bool Step(std::int64_t ms, const Periods& periods, const RunOptions& options);
  void ApplyFaults(double t_s);
  void SendCenterCommand(double t_s);
  void Deliver(double t_s);
  // The served trucks' cables and frames, to their processes.
  void ServeTrucks(std::int64_t ms, double t_s, std::int64_t control_ms);
  // The programs here: their link sessions polled, each control cycle at its own phase.
  void StepPrograms(std::int64_t ms, double t_s, std::int64_t control_ms, LiveLink* live);

  // Truck `i`'s state and camera, to the viewer, after its control cycle.
  void ShowTruck(std::size_t i, double t_s, const truck::TruckProgram& program);
  std::optional<ProgramView> View(std::size_t i) const;
  std::vector<std::optional<ProgramView>> Views() const;

  Status status_;
  const Scenario& scenario_;
  World world_;
  PlatoonNetwork network_;
  TruckHost* host_;
  bool sensing_;  // perception on rendered frames and simulated scans
  FaultDriver faults_;
  CenterCommands center_;
  GroundTruth truth_;
  RunMetrics metrics_;
  TruckInputs inputs_;
  TruckPrograms programs_;
  // With a recording: each truck's file, which its program writes through.
  RecordSinks sinks_;
  // With a viewer (RunOptions::viewer): what it is shown.
  std::unique_ptr<RunViewer> viewer_;
  RunRecord record_;
};

}  // namespace cyclops::sim
