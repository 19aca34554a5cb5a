#include "lockstep_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "cyclops/sim/obstacle_footprint.hpp"
#include "cyclops/sim/sim_truck.hpp"
#include "cyclops/truck/truck_perception.hpp"
#include "cyclops/truck/truck_stack.hpp"
#include "truck_setup.hpp"

namespace cyclops::sim {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
// The world clock starts at 1 s (see SimClock); scenario time starts at 0.
constexpr double kStartS = 1.0;

bool Senses(const Scenario& scenario, const RunOptions& options) {
  return options.host == nullptr && scenario.camera.render &&
         scenario.perception.mode == PerceptionMode::kSensors;
}

}  // namespace

LockstepRun::LockstepRun(const Scenario& scenario, Track track, const Road& road, const Lane& lane,
                         const RunOptions& options)
    : scenario_(scenario),
      world_(std::move(track), StartSpecs(scenario, road, lane), scenario.seed),
      network_(scenario.network, scenario.trucks.size(), scenario.seed),
      host_(options.host),
      sensing_(Senses(scenario, options)),
      faults_(scenario, road, lane),
      center_(scenario),
      truth_(world_, road, lane),
      metrics_(scenario, sensing_),
      inputs_(scenario, world_, truth_, faults_.state(), metrics_, sensing_),
      programs_(scenario.trucks.size()) {
  if (host_ != nullptr) {
    status_ = CheckServable(scenario);
    if (!status_.ok()) {
      return;
    }
  }
  for (const ObstacleSpec& o : scenario.obstacles) {
    world_.SetObstacleActive(world_.AddObstacle(ObstacleFootprint(o, road, lane), o.height_m),
                             false);  // ApplyFaults sets it by its time
  }
  if (!options.record_dir.empty()) {
    Result<RecordSinks> sinks = OpenRecordings(scenario, options.record_dir);
    if (!sinks.ok()) {
      status_ = sinks.status();
      return;
    }
    sinks_ = std::move(sinks).value();
  }
  for (std::size_t i = 0; host_ == nullptr && i < programs_.size(); ++i) {
    status_ = StartStack(i);
    if (!status_.ok()) {
      return;
    }
  }
  if (scenario.camera.render || host_ != nullptr) {
    status_ = SetUpCameras();
    if (!status_.ok()) {
      return;
    }
  }
  if (options.viewer != nullptr && host_ == nullptr) {
    viewer_ =
        std::make_unique<RunViewer>(scenario, world_, *options.viewer, options.viewer_options);
    inputs_.ShowTo(viewer_.get(), kStartS);
  }
  record_.scenario = scenario.name;
  record_.seed = scenario.seed;
}

Status LockstepRun::StartStack(std::size_t i) {
  const Result<TruckProgramSpec> spec_or = ProgramSpecFor(scenario_, i);
  if (!spec_or.ok()) {
    return spec_or.status();
  }
  const TruckProgramSpec& spec = *spec_or;
  Result<std::unique_ptr<truck::TruckProgram>> program =
      truck::TruckProgram::Create(spec.stack, spec.perception, world_.truck(i).link(),
                                  world_.clock(), sinks_.empty() ? nullptr : sinks_[i].get());
  if (!program.ok()) {
    return program.status();
  }
  programs_[i] = std::move(program).value();
  return Status::Ok();
}

Status LockstepRun::SetUpCameras() {
  CameraRig& cameras = inputs_.UseCameras(world_.track(), scenario_.seed);
  for (std::size_t i = 0; i < scenario_.trucks.size(); ++i) {
    const CameraConfig config = CameraConfigFor(scenario_, i);
    cameras.Add(config, scenario_.seed * 1000003u + i);
    Status region;
    if (sensing_) {
      // Only the pixels perception reads are drawn; snapshots are drawn whole.
      region = cameras.SetRegion(i, programs_[i]->perception()->PixelsRead());
    } else if (host_ != nullptr) {
      // The truck's process reads what its own perception would here (it runs the same
      // configuration); drawing only that keeps three cameras in real time.
      TruckSpec spec = TruckSpec::ForTruck(scenario_.trucks[i].id, scenario_.trucks[i].name);
      spec.geometry = scenario_.GeometryOf(i);
      truck::TruckPerceptionConfig served = PerceptionOf(scenario_, config, spec, i == 0);
      truck::TruckStackConfig unused;
      if (Status s = scenario_.ApplyParams(i, unused, served); !s.ok()) {
        return s;
      }
      Result<truck::TruckPerception> reads = truck::TruckPerception::Create(served);
      if (!reads.ok()) {
        return reads.status();
      }
      region = cameras.SetRegion(i, reads->PixelsRead());
    }
    if (!region.ok()) {
      return region;
    }
  }
  return Status::Ok();
}

LockstepRun::Periods LockstepRun::PeriodsOf() const {
  return {std::max<std::int64_t>(1, std::llround(1000.0 / scenario_.control_rate_hz)),
          std::max<std::int64_t>(1, std::llround(scenario_.center_period_s * 1000.0)),
          std::max<std::int64_t>(1, std::llround(1000.0 / scenario_.sample_rate_hz)),
          std::llround(RunMetrics::kPeriodS * 1000.0)};
}

RunRecord LockstepRun::Execute(const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const auto steps = static_cast<std::int64_t>(std::llround(scenario_.duration_s * 1000.0));
  const Periods periods = PeriodsOf();
  std::int64_t ms = 0;
  for (; ms < steps; ++ms) {
    if (!Step(ms, periods, options)) {
      break;
    }
  }
  if (viewer_) {
    viewer_->Finish();
    record_.viewer = viewer_->written();
  }
  metrics_.Finish(record_);
  inputs_.Finish(record_);
  for (auto& sink : sinks_) {
    if (const Status closed = sink->Close(); !closed.ok() && status_.ok()) {
      status_ = closed;
    }
  }
  record_.sim_time_s = static_cast<double>(ms) * 1e-3;
  record_.onsets = faults_.schedule().onsets();
  record_.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  record_.v2v_sent = network_.counters().sent;
  record_.v2v_lost = network_.counters().lost + network_.counters().cut;
  return std::move(record_);
}

bool LockstepRun::Step(std::int64_t ms, const Periods& periods, const RunOptions& options) {
  const double t = static_cast<double>(ms) * 1e-3;
  ApplyFaults(t);
  if (const std::optional<double> begun = faults_.schedule().all_begun_s();
      scenario_.end_after_onsets_s && begun && t >= *begun + *scenario_.end_after_onsets_s) {
    return false;
  }
  if (options.live != nullptr) {
    options.live->Pace(t);
  }
  if (host_ != nullptr) {
    host_->Pace(t);
  }
  if (ms % periods.center_ms == 0) {
    if (options.live != nullptr) {
      if (auto command = options.live->TakeCommand()) {
        center_.TakeOver(*command);
      }
    }
    SendCenterCommand(t);
  }
  Deliver(t);
  if (host_ != nullptr) {
    ServeTrucks(ms, t, periods.control_ms);
  }
  StepPrograms(ms, t, periods.control_ms, options.live);
  world_.Step();
  inputs_.FeedScans(programs_);
  if (viewer_) {
    viewer_->OnWorld(t);
  }
  if (options.live != nullptr) {
    options.live->OnWorld(t, world_);
  }
  if (host_ != nullptr) {
    host_->OnWorld(world_, faults_.state().lidar_out);
  }
  if (ms % periods.metrics_ms == 0) {
    metrics_.Measure(world_.time_s() - kStartS, world_, truth_, Views());
  }
  if (ms % periods.sample_ms == 0) {
    metrics_.AddSamples(t, world_, truth_, Views());
  }
  if (options.progress && ms % 1000 == 999) {
    options.progress(static_cast<double>(ms + 1) * 1e-3, scenario_.duration_s);
  }
  return true;
}

void LockstepRun::ApplyFaults(double t_s) {
  const std::vector<ProcessChange>& changes = faults_.Step(t_s, world_, network_);
  for (std::size_t i = 0; i < changes.size(); ++i) {
    if (changes[i] == ProcessChange::kCrashed) {
      programs_[i].reset();  // the process is gone, with everything it knew
    } else if (changes[i] == ProcessChange::kRestarted) {
      // Restarted: a fresh process, handshaking with the firmware again. It started once with
      // the same configuration, so it starts again; should it not, the run says so.
      if (Status started = StartStack(i); !started.ok() && status_.ok()) {
        status_ = std::move(started);
      }
    }
  }
}

void LockstepRun::SendCenterCommand(double t_s) {
  const bool outside = center_.outside();
  const CenterCommand c = center_.Next(t_s, world_.clock().Now(), faults_.state().center_estop);
  if (viewer_) {
    viewer_->OnCommand(t_s, c);
  }
  if (host_ != nullptr && !outside) {
    host_->OnCenter(c);
    return;
  }
  network_.SendCommand(c, t_s);
}

void LockstepRun::Deliver(double t_s) {
  for (const PlatoonNetwork::Delivery& d : network_.TakeDue(t_s)) {
    truck::TruckProgram* program = programs_[d.to].get();
    if (program == nullptr) {
      continue;  // a crashed truck hears nothing
    }
    if (const auto* command = std::get_if<CenterCommand>(&d.message)) {
      program->OnCenter(*command);
    } else {
      program->OnPlatoonState(std::get<PlatoonState>(d.message));
    }
  }
}

void LockstepRun::ServeTrucks(std::int64_t ms, double t_s, std::int64_t control_ms) {
  for (std::size_t i = 0; i < programs_.size(); ++i) {
    host_->Exchange(i, world_.truck(i).link());
    const auto phase = static_cast<std::int64_t>(7 * i) % control_ms;
    if (ms % control_ms == phase) {
      inputs_.TakeFrame(i, t_s, static_cast<double>(control_ms) * 1e-3);
      host_->OnFrame(i, inputs_.frame(i), t_s);
    }
  }
}

void LockstepRun::StepPrograms(std::int64_t ms, double t_s, std::int64_t control_ms,
                               LiveLink* live) {
  for (std::size_t i = 0; i < programs_.size(); ++i) {
    if (programs_[i] == nullptr) {
      if (viewer_) {
        viewer_->OnNoProgram(i);
      }
      continue;
    }
    truck::TruckProgram& program = *programs_[i];
    program.Poll();
    // The trucks' cycles are not synchronised: each starts at its own phase.
    const auto phase = static_cast<std::int64_t>(7 * i) % control_ms;
    if (ms % control_ms == phase) {
      const double period_s = static_cast<double>(control_ms) * 1e-3;
      inputs_.TakeFrame(i, t_s, period_s);
      inputs_.FeedLane(i, t_s, program);
      program.ControlStep(period_s);
      network_.BroadcastState(i, program.stack().state(), t_s);
      if (viewer_) {
        ShowTruck(i, t_s, program);
      }
      if (live != nullptr) {
        live->OnState(i, program.stack().state());
        if (sensing_ && live->WantsLanePicture(i, t_s)) {
          if (std::optional<cv::Mat> picture =
                  program.perception()->LaneOverlay(inputs_.frame(i))) {
            live->OnLanePicture(i, t_s, *picture);
          }
        }
      }
    }
  }
}

void LockstepRun::ShowTruck(std::size_t i, double t_s, const truck::TruckProgram& program) {
  viewer_->OnState(i, t_s, program.stack().state());
  if (inputs_.has_cameras() && viewer_->WantsFrame(i, t_s)) {
    const cv::Mat& frame = inputs_.frame(i);
    const truck::TruckPerception* perception = program.perception();
    viewer_->OnFrame(i, t_s, frame, perception);
  }
}

std::optional<ProgramView> LockstepRun::View(std::size_t i) const {
  if (host_ != nullptr) {
    const std::optional<PlatoonState> s = host_->Reported(i);
    if (!s) {
      return std::nullopt;
    }
    return ProgramView{s->mode,
                       s->reference_mps,
                       s->gap_reference_m,
                       kNan,
                       s->faults,
                       s->cause,
                       s->lane_offset_m.value_or(kNan)};
  }
  if (programs_[i] == nullptr) {
    return std::nullopt;
  }
  const truck::TruckStack& stack = programs_[i]->stack();
  return ProgramView{stack.mode(),
                     stack.state().reference_mps,
                     stack.gap_reference_m(),
                     stack.steer_rad(),
                     stack.state().faults,
                     stack.decision().cause,
                     stack.state().lane_offset_m.value_or(kNan)};
}

std::vector<std::optional<ProgramView>> LockstepRun::Views() const {
  std::vector<std::optional<ProgramView>> views;
  views.reserve(programs_.size());
  for (std::size_t i = 0; i < programs_.size(); ++i) {
    views.push_back(View(i));
  }
  return views;
}

}  // namespace cyclops::sim
