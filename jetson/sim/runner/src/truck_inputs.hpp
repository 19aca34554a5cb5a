#pragma once

// What each truck's program is given from its sensors, as the faults leave them: its camera's
// frame, and the lane and the trailer (or obstacle) ahead, perceived by the program itself from
// the frame and the lidar's scans (perception mode `sensors`) or handed to it from the truth.
// Perception's errors go to the metrics as they arise.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <vector>

#include "camera_rig.hpp"
#include "cyclops/sim/fault_schedule.hpp"
#include "cyclops/sim/run_record.hpp"
#include "cyclops/sim/scenario.hpp"
#include "cyclops/sim/world.hpp"
#include "cyclops/truck/truck_program.hpp"
#include "ground_truth.hpp"
#include "run_metrics.hpp"
#include "sensor_faults.hpp"

namespace cyclops::sim {

using TruckPrograms = std::vector<std::unique_ptr<truck::TruckProgram>>;

class RunViewer;

class TruckInputs {
 public:
  // Everything given must outlive the inputs. `sensing`: the programs perceive.
  TruckInputs(const Scenario& scenario, World& world, GroundTruth& truth, const FaultState& faults,
              RunMetrics& metrics, bool sensing);

  // Gives the trucks cameras (CameraRig's arguments), to be added to the rig returned; without
  // them no frame is taken.
  CameraRig& UseCameras(const Track& track, std::uint64_t seed);

  // Truck `i`'s camera takes its frame of the control cycle of `period_s` that starts at
  // `t_s`; a scenario's snapshot falls in one.
  void TakeFrame(std::size_t i, double t_s, double period_s);
  const cv::Mat& frame(std::size_t i) const { return frames_[i]; }

  // Truck `i`'s lane for this control cycle: perceived in its frame, or the truth.
  void FeedLane(std::size_t i, double t_s, truck::TruckProgram& program);
  // Every truck's completed lidar revolutions since the last step.
  void FeedScans(const TruckPrograms& programs);

  // Every scan as its truck received it goes to `viewer` too, stamped in scenario time (the
  // world's clock less `world_start_s`).
  void ShowTo(RunViewer* viewer, double world_start_s) {
    viewer_ = viewer;
    world_start_s_ = world_start_s;
  }
  bool has_cameras() const { return cameras_.has_value(); }

  // The frames counted and the snapshots, into `record`.
  void Finish(RunRecord& record);

 private:
  void FeedPerceivedLane(std::size_t i, double t_s, truck::TruckProgram& program);
  void FeedPerceivedScan(std::size_t i, LidarScan& scan, truck::TruckProgram& program);
  // When truck `i`'s revolution completed, on the world's clock.
  double CompletedS(std::size_t i, const LidarScan& scan) const;

  const Scenario& scenario_;
  World& world_;
  GroundTruth& truth_;
  const FaultState& faults_;
  RunMetrics& metrics_;
  bool sensing_;
  std::optional<CameraRig> cameras_;
  SensorFaults sensor_faults_;
  std::vector<cv::Mat> frames_;
  std::uint64_t camera_frames_ = 0;
  std::vector<CameraSnapshot> snapshots_;
  RunViewer* viewer_ = nullptr;
  double world_start_s_ = 0.0;
};

}  // namespace cyclops::sim
