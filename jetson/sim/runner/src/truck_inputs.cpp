#include "truck_inputs.hpp"

#include <algorithm>

#include "cyclops/sim/sim_truck.hpp"
#include "run_viewer.hpp"

namespace cyclops::sim {

TruckInputs::TruckInputs(const Scenario& scenario, World& world, GroundTruth& truth,
                         const FaultState& faults, RunMetrics& metrics, bool sensing)
    : scenario_(scenario),
      world_(world),
      truth_(truth),
      faults_(faults),
      metrics_(metrics),
      sensing_(sensing),
      sensor_faults_(scenario.trucks.size(), scenario.seed),
      frames_(scenario.trucks.size()) {}

CameraRig& TruckInputs::UseCameras(const Track& track, std::uint64_t seed) {
  return cameras_.emplace(track, seed);
}

void TruckInputs::TakeFrame(std::size_t i, double t_s, double period_s) {
  if (!cameras_) {
    return;
  }
  const bool snapshot =
      std::any_of(scenario_.camera.snapshots_s.begin(), scenario_.camera.snapshots_s.end(),
                  [&](double at) { return at <= t_s && at > t_s - period_s; });
  // frames_[i] shares the pixels of the renderer's own frame (or of the frozen one): a fault
  // that changes them writes a frame of its own instead.
  std::optional<cv::Mat> repeated = sensor_faults_.Repeated(i, faults_);
  const cv::Mat taken = repeated ? *repeated : cameras_->Take(i, world_, snapshot);
  frames_[i] = sensor_faults_.Degraded(i, faults_, taken);
  ++camera_frames_;
  if (snapshot) {
    const cv::Mat& f = frames_[i];
    snapshots_.push_back({scenario_.trucks[i].name, t_s, f.cols, f.rows,
                          std::vector<std::uint8_t>(f.datastart, f.dataend)});
  }
}

void TruckInputs::FeedLane(std::size_t i, double t_s, truck::TruckProgram& program) {
  if (sensing_) {
    FeedPerceivedLane(i, t_s, program);
    return;
  }
  // Without rendered frames there is no camera to fail: a lane loss is perception's.
  program.OnCamera({world_.clock().Now(), true});
  if (faults_.lane_out[i]) {
    return;
  }
  program.OnLane(truth_.PerfectLane(i));
}

void TruckInputs::FeedPerceivedLane(std::size_t i, double t_s, truck::TruckProgram& program) {
  const double speed = static_cast<double>(world_.truck(i).plant().speed_mps());
  const std::optional<LaneEstimate> lane =
      program.OnFrame(frames_[i], world_.clock().Now(), speed, !faults_.lane_out[i]);
  metrics_.OnFrame(i, t_s, program.perception()->health().healthy, lane, truth_);
}

void TruckInputs::FeedPerceivedScan(std::size_t i, LidarScan& scan, truck::TruckProgram& program) {
  sensor_faults_.Degrade(i, faults_, scan);
  const std::uint64_t rejected = program.perception()->scans_rejected();
  // Stamped when the revolution completed: its start and one period, not the step it is read
  // in, which would jitter the tracker's time steps by up to a control cycle.
  const double completed_s = CompletedS(i, scan);
  if (viewer_ != nullptr) {
    viewer_->OnScan(i, completed_s - world_start_s_, scan);
  }
  const std::optional<TrailerEstimate> trailer = program.OnScan(
      0.0, scan.angle_step_rad, scan.ranges_m,
      TimePoint(std::chrono::duration_cast<Duration>(std::chrono::duration<double>(completed_s))));
  metrics_.OnScan(i, program.perception()->scans_rejected() - rejected, trailer, truth_);
}

double TruckInputs::CompletedS(std::size_t i, const LidarScan& scan) const {
  return scan.start_time_s + 1.0 / world_.truck(i).spec().lidar.rate_hz;
}

void TruckInputs::FeedScans(const TruckPrograms& programs) {
  for (std::size_t i = 0; i < programs.size(); ++i) {
    // Every truck's scans are drained, so that a dropout discards rather than delays them.
    auto taken = world_.truck(i).TakeScans();
    truck::TruckProgram* program = programs[i].get();
    if (sensing_) {
      if (!faults_.lidar_out[i] && program != nullptr) {
        for (LidarScan& scan : taken) {
          FeedPerceivedScan(i, scan, *program);
        }
      }
      continue;
    }
    if (taken.empty() || faults_.lidar_out[i] || program == nullptr) {
      continue;
    }
    if (viewer_ != nullptr) {
      for (const LidarScan& scan : taken) {
        viewer_->OnScan(i, CompletedS(i, scan) - world_start_s_, scan);
      }
    }
    LidarReport report;
    report.stamp = world_.clock().Now();
    report.ahead = i > 0 ? std::optional(truth_.Predecessor(i))
                         : truth_.ObstacleAhead(i, program->stack().state().path_curvature_per_m);
    program->OnLidar(report);
  }
}

void TruckInputs::Finish(RunRecord& record) {
  record.camera_frames = camera_frames_;
  record.snapshots = std::move(snapshots_);
}

}  // namespace cyclops::sim
