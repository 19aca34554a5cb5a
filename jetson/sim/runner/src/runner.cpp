#include "cyclops/sim/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/core.hpp>
#include <optional>

#include "cyclops/sim/camera_renderer.hpp"
#include "cyclops/sim/fault_schedule.hpp"
#include "cyclops/sim/obstacle_footprint.hpp"
#include "cyclops/sim/platoon_network.hpp"
#include "cyclops/sim/world.hpp"
#include "cyclops/truck/file_record_sink.hpp"
#include "cyclops/truck/recording.hpp"
#include "cyclops/truck/truck_perception.hpp"
#include "cyclops/truck/truck_program.hpp"
#include "cyclops/truck/truck_stack.hpp"

namespace cyclops::sim {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
// The preview point: 1.04 m ahead of the lidar in the original calibration
// (shared/reference/original-implementation.md 2.6).
constexpr double kPreviewAheadOfLidarM = 1.04;
constexpr double kMetricsPeriodS = 0.01;
// A leader's manoeuvre (a change of target speed or gap) is followed for this long after it
// ends when string stability is judged.
constexpr double kManoeuvreSettleS = 8.0;

perception::RoiMode RoiModeOf(const std::string& name) {
  return name == "static" ? perception::RoiMode::kStatic
         : name == "rows" ? perception::RoiMode::kRows
                          : perception::RoiMode::kWedge;
}

// Truck `i`'s camera: each truck its own calibration of the original lens (the three were
// fitted apart), or the wide lens.
CameraConfig CameraConfigFor(const Scenario& scenario, std::size_t i) {
  CameraConfig config;
  config.noise_dn = scenario.camera.noise_dn;
  config.exposure = scenario.camera.exposure;
  config.blur_px = scenario.camera.blur_px;
  config.intrinsics =
      scenario.camera.lens == "original"
          ? CameraIntrinsics::OriginalTruck(static_cast<int>(std::min(scenario.trucks[i].id, 2u)))
          : CameraIntrinsics::WideLens();
  return config;
}

// The leader's emergency braking corridor: its tractor's half width, its trailer's
// off-tracking, its lidar's place.
perception::SweptPathParams LeaderSweptPath(const TruckSpec& spec) {
  perception::SweptPathParams p;
  p.half_width_m = 0.5 * spec.geometry.tractor_width_m;
  p.trailer_length_m = spec.geometry.trailer_length_m;
  p.lidar_forward_m = spec.lidar_forward_m;
  return p;
}

// The truck's perception for its simulated camera (perfectly calibrated: the detector's
// calibration is the renderer's) and lidar.
truck::TruckPerceptionConfig PerceptionOf(const Scenario& scenario, const CameraConfig& camera,
                                          const TruckSpec& spec, bool leader) {
  truck::TruckPerceptionConfig c;
  c.camera.kind = perception::BirdsEyeCalibration::Kind::kMount;
  c.camera.intrinsics = camera.intrinsics;
  const auto& m = camera.mount;
  c.camera.pose = {m.forward_m, m.left_m, m.height_m, m.pitch_down_rad, m.yaw_rad, m.roll_rad};
  c.camera.lidar_forward_m = spec.lidar_forward_m;
  c.lane.preview_m = spec.lidar_forward_m + kPreviewAheadOfLidarM;
  c.lane.roi_mode = RoiModeOf(scenario.perception.roi);
  c.lidar_forward_m = spec.lidar_forward_m;
  c.lidar_min_range_m = spec.lidar.min_range_m;
  c.lidar_max_range_m = spec.lidar.max_range_m;
  c.health_gates_lane = scenario.perception.camera_health;
  c.original_detector = scenario.perception.detector == "original";
  if (leader) {
    c.obstacle_path = LeaderSweptPath(spec);
  }
  return c;
}

// Each truck's rear axle at t 0, as arc length along the road: the leader at start_s_m, each
// follower behind its predecessor by that one's rear axle to its trailer's rear face, the
// gap, and this truck's lidar ahead of its rear axle (straight-line lengths along the lane).
std::vector<double> StartArcLengths(const Scenario& sc) {
  std::vector<double> starts;
  double s = sc.start_s_m;
  for (std::size_t i = 0; i < sc.trucks.size(); ++i) {
    if (i > 0) {
      const TractorTrailerGeometry g =
          TruckSpec::ForTruck(sc.trucks[i - 1].id, sc.trucks[i - 1].name).geometry;
      const double rear_overhang = g.trailer_length_m + g.hitch_offset_m + g.trailer_rear_m;
      s -= rear_overhang + sc.initial_gap_m +
           TruckSpec::ForTruck(sc.trucks[i].id, sc.trucks[i].name).lidar_forward_m;
    }
    starts.push_back(s);
  }
  return starts;
}

std::vector<Vec2> ObstaclePlaces(const Scenario& scenario, const Road& road, const Lane& lane) {
  std::vector<Vec2> places;
  for (const ObstacleSpec& o : scenario.obstacles) {
    places.push_back(ObstacleFootprint(o, road, lane).centre);
  }
  return places;
}

std::vector<ArcLengthUnwrapper> Unwrappers(const Scenario& scenario, const Road& road) {
  std::vector<ArcLengthUnwrapper> out;
  for (const double s : StartArcLengths(scenario)) {
    out.emplace_back(s, road.closed() ? road.length_m() : 0.0);
  }
  return out;
}

// The scene as the lock-step loop sees it.
class Run {
 public:
  Run(const Scenario& scenario, Track track, const Road& road, const Lane& lane,
      const RunOptions& options)
      : scenario_(scenario),
        road_(road),
        lane_(lane),
        world_(std::move(track), Specs(scenario, road, lane), scenario.seed),
        network_(scenario.network, scenario.trucks.size(), scenario.seed),
        host_(options.host),
        schedule_(scenario, TruckSpec::ForTruck(0, "").lidar_forward_m,
                  road.closed() ? road.length_m() : 0.0, ObstaclePlaces(scenario, road, lane)),
        progress_(scenario.trucks.size()),
        unwrappers_(Unwrappers(scenario, road)) {
    const std::size_t n = scenario.trucks.size();
    if (host_ != nullptr) {
      status_ = CheckServable(scenario);
      if (!status_.ok()) {
        return;
      }
    }
    for (const ObstacleSpec& o : scenario.obstacles) {
      world_.SetObstacleActive(world_.AddObstacle(ObstacleFootprint(o, road_, lane_), o.height_m),
                               false);  // ApplyFaults sets it by its time
    }
    programs_.resize(n);
    sensing_ = host_ == nullptr && scenario.camera.render &&
               scenario.perception.mode == PerceptionMode::kSensors;
    if (!options.record_dir.empty()) {
      status_ = OpenRecordings(options.record_dir);
      if (!status_.ok()) {
        return;
      }
    }
    for (std::size_t i = 0; host_ == nullptr && i < n; ++i) {
      status_ = StartStack(i);
      if (!status_.ok()) {
        return;
      }
    }
    if (scenario.camera.render || host_ != nullptr) {
      paint_ = std::make_unique<PaintMap>(world_.track());
      floor_ = std::make_unique<FloorTexture>(*paint_, FloorLook{}, scenario.seed);
      far_floor_ =
          std::make_unique<FloorTexture>(*paint_, FloorLook{}, scenario.seed, FloorDetail::Far());
      for (std::size_t i = 0; i < n; ++i) {
        const CameraConfig config = CameraConfigFor(scenario, i);
        const std::uint64_t seed = scenario.seed * 1000003u + i;
        // Trucks with the same camera share its tables (the original trucks' lenses differ).
        if (i > 0 && config == cameras_.front()->config()) {
          cameras_.push_back(std::make_unique<CameraRenderer>(cameras_.front()->Twin(seed)));
        } else {
          cameras_.push_back(std::make_unique<CameraRenderer>(
              config, *floor_, seed, FarFloor{far_floor_.get(), FarFloorFrom(config)}));
        }
        if (sensing_) {
          // Only the pixels perception reads are drawn; snapshots are drawn whole.
          status_ = cameras_.back()->SetRegion(programs_[i]->perception()->PixelsRead());
        } else if (host_ != nullptr) {
          // The truck's process reads what its own perception would here (it runs the same
          // configuration); drawing only that keeps three cameras in real time.
          const TruckSpec spec =
              TruckSpec::ForTruck(scenario.trucks[i].id, scenario.trucks[i].name);
          truck::TruckPerceptionConfig served = PerceptionOf(scenario, config, spec, i == 0);
          truck::TruckStackConfig unused;
          if (status_ = scenario.ApplyParams(i, unused, served); !status_.ok()) {
            return;
          }
          Result<truck::TruckPerception> reads = truck::TruckPerception::Create(served);
          if (!reads.ok()) {
            status_ = reads.status();
            return;
          }
          status_ = cameras_.back()->SetRegion(reads->PixelsRead());
        }
        if (!status_.ok()) {
          return;
        }
      }
      frames_.resize(n);
      frozen_.resize(n);
      sensor_noise_.emplace(scenario.seed ^ 0x5EED5u);
    }
    crashed_.assign(n, false);
    record_.scenario = scenario.name;
    record_.seed = scenario.seed;
    record_.samples.resize(n);
    record_.trucks.resize(n);
    last_mode_.assign(n, truck::Mode::kNormal);
    colliding_.assign(n, false);
    departed_.assign(n, false);
    sums_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      record_.trucks[i].name = scenario.trucks[i].name;
      record_.trucks[i].id = scenario.trucks[i].id;
      record_.trucks[i].min_gap_m = std::numeric_limits<double>::infinity();
      record_.trucks[i].min_gap_fraction = std::numeric_limits<double>::infinity();
      if (sensing_) {
        record_.trucks[i].perception.emplace();
      }
    }
    perception_sums_.resize(n);
    camera_healthy_.assign(n, true);
  }

  const Status& status() const { return status_; }

  RunRecord Execute(const RunOptions& options) {
    const auto wall_start = std::chrono::steady_clock::now();
    const auto steps = static_cast<std::int64_t>(std::llround(scenario_.duration_s * 1000.0));
    const auto control_period_ms =
        std::max<std::int64_t>(1, std::llround(1000.0 / scenario_.control_rate_hz));
    const auto center_period_ms =
        std::max<std::int64_t>(1, std::llround(scenario_.center_period_s * 1000.0));
    const auto sample_period_ms =
        std::max<std::int64_t>(1, std::llround(1000.0 / scenario_.sample_rate_hz));
    const auto metrics_period_ms = std::llround(kMetricsPeriodS * 1000.0);
    std::int64_t ms = 0;
    for (; ms < steps; ++ms) {
      const double t = static_cast<double>(ms) * 1e-3;
      ApplyFaults(t);
      if (const std::optional<double> begun = schedule_.all_begun_s();
          scenario_.end_after_onsets_s && begun && t >= *begun + *scenario_.end_after_onsets_s) {
        break;
      }
      if (options.live != nullptr) {
        options.live->Pace(t);
      }
      if (host_ != nullptr) {
        host_->Pace(t);
      }
      if (ms % center_period_ms == 0) {
        if (options.live != nullptr) {
          if (auto command = options.live->TakeCommand()) {
            outside_command_ = command;
          }
        }
        SendCenterCommand(t);
      }
      Deliver(t);
      for (std::size_t i = 0; host_ != nullptr && i < programs_.size(); ++i) {
        host_->Exchange(i, world_.truck(i).link());
        const auto phase = static_cast<std::int64_t>(7 * i) % control_period_ms;
        if (ms % control_period_ms == phase) {
          RenderCamera(i, t, static_cast<double>(control_period_ms) * 1e-3);
          host_->OnFrame(i, frames_[i], t);
        }
      }
      for (std::size_t i = 0; i < programs_.size(); ++i) {
        if (programs_[i] == nullptr) {
          continue;
        }
        programs_[i]->Poll();
        // The trucks' cycles are not synchronised: each starts at its own phase.
        const auto phase = static_cast<std::int64_t>(7 * i) % control_period_ms;
        if (ms % control_period_ms == phase) {
          RenderCamera(i, t, static_cast<double>(control_period_ms) * 1e-3);
          FeedLane(i, t);
          programs_[i]->ControlStep(static_cast<double>(control_period_ms) * 1e-3);
          network_.BroadcastState(i, programs_[i]->stack().state(), t);
          if (options.live != nullptr) {
            options.live->OnState(i, programs_[i]->stack().state());
          }
        }
      }
      world_.Step();
      FeedTrailers();
      if (host_ != nullptr) {
        host_->OnWorld(world_, faults().lidar_out);
      }
      if (ms % metrics_period_ms == 0) {
        Measure(world_.time_s() - kStartS);
      }
      if (ms % sample_period_ms == 0) {
        SampleAll(t);
      }
      if (options.progress && ms % 1000 == 999) {
        options.progress(static_cast<double>(ms + 1) * 1e-3, scenario_.duration_s);
      }
    }
    Finish();
    for (auto& sink : sinks_) {
      if (const Status closed = sink->Close(); !closed.ok() && status_.ok()) {
        status_ = closed;
      }
    }
    record_.sim_time_s = static_cast<double>(ms) * 1e-3;
    record_.onsets = schedule_.onsets();
    record_.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    record_.v2v_sent = network_.counters().sent;
    record_.v2v_lost = network_.counters().lost + network_.counters().cut;
    return std::move(record_);
  }

 private:
  // The world clock starts at 1 s (see SimClock); scenario time starts at 0.
  static constexpr double kStartS = 1.0;

  static std::vector<TruckSpec> Specs(const Scenario& sc, const Road& road, const Lane& lane) {
    std::vector<TruckSpec> specs;
    const std::vector<double> starts = StartArcLengths(sc);
    for (std::size_t i = 0; i < sc.trucks.size(); ++i) {
      TruckSpec spec = TruckSpec::ForTruck(sc.trucks[i].id, sc.trucks[i].name);
      const double s = starts[i];
      const Pose2 centre = road.PoseAt(s);
      spec.start.rear_axle = road.PointAt(s, lane.offset_m);
      spec.start.tractor_heading_rad = centre.heading_rad;
      const double trailer_s = s - (spec.geometry.trailer_length_m + spec.geometry.hitch_offset_m);
      spec.start.trailer_heading_rad = road.PoseAt(trailer_s).heading_rad;
      specs.push_back(spec);
    }
    return specs;
  }

  // What the report needs of a truck's program.
  struct ProgramView {
    truck::Mode mode = truck::Mode::kSafeStop;
    double reference_mps = 0.0;
    double gap_reference_m = 0.0;
    double steer_rad = kNan;  // not on the platoon network: unknown for a served truck
    std::uint32_t faults = 0;
    std::uint32_t cause = 0;
  };

  // Nothing while the truck runs no program (crashed, or not heard from yet).
  std::optional<ProgramView> View(std::size_t i) const {
    if (host_ != nullptr) {
      const std::optional<truck::PlatoonState> s = host_->Reported(i);
      if (!s) {
        return std::nullopt;
      }
      return ProgramView{s->mode, s->reference_mps, s->gap_reference_m, kNan, s->faults, s->cause};
    }
    if (programs_[i] == nullptr) {
      return std::nullopt;
    }
    const truck::TruckStack& stack = programs_[i]->stack();
    return ProgramView{stack.mode(),      stack.state().reference_mps, stack.gap_reference_m(),
                       stack.steer_rad(), stack.state().faults,        stack.decision().cause};
  }

  Status OpenRecordings(const std::string& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      return Status(StatusCode::kUnavailable, dir + ": " + ec.message());
    }
    Result<std::uint32_t> crc = truck::FileCrc32(scenario_.file);
    if (!crc.ok()) {
      return crc.status();
    }
    for (std::size_t i = 0; i < scenario_.trucks.size(); ++i) {
      const truck::RecordingMetadata meta = {
          {"origin", "cyclops-sim"},
          {"scenario", std::filesystem::absolute(scenario_.file).string()},
          {"scenario_crc32", std::to_string(*crc)},
          {"truck", scenario_.trucks[i].name},
          {"truck_index", std::to_string(i)},
          {"seed", std::to_string(scenario_.seed)}};
      Result<truck::RecordingWriter> w =
          truck::RecordingWriter::Create(RecordingPath(dir, scenario_.trucks[i].name), meta);
      if (!w.ok()) {
        return w.status();
      }
      // The run waits for the disk rather than lose the recording: it is not real time.
      sinks_.push_back(std::make_unique<truck::FileRecordSink>(
          std::move(w).value(), truck::FileRecordSink::kDefaultMaxQueuedBytes,
          truck::FileRecordSink::WhenBehind::kWait));
    }
    return Status::Ok();
  }

  Status StartStack(std::size_t i) {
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

  bool Active(const FaultSpec& f, double t) const {
    return t >= f.t_s && (f.duration_s <= 0.0 || t < f.t_s + f.duration_s);
  }

  std::size_t IndexOf(const std::string& name) const {
    for (std::size_t i = 0; i < scenario_.trucks.size(); ++i) {
      if (scenario_.trucks[i].name == name) {
        return i;
      }
    }
    return 0;  // the loader checked the name
  }

  // Each truck's arc length along the road, for faults and obstacles placed by position.
  void TrackProgress() {
    for (std::size_t i = 0; i < progress_.size(); ++i) {
      const Vec2 rear = world_.truck(i).state().rear_axle;
      progress_[i].rear_axle = rear;
      if (schedule_.needs_progress()) {
        progress_[i].s_m = unwrappers_[i].Update(road_.Locate(rear).s_m);
      }
    }
  }

  void ApplyFaults(double t) {
    TrackProgress();
    const FaultState& f = schedule_.Update(t, progress_);
    for (std::size_t k = 0; k < scenario_.obstacles.size(); ++k) {
      world_.SetObstacleActive(k, f.obstacle_active[k]);
    }
    for (std::size_t i = 0; i < programs_.size(); ++i) {
      network_.SetIsolated(i, f.isolated[i]);
      network_.SetExtraDelay(i, f.extra_delay_s[i]);
      world_.truck(i).pipe().set_connected(!f.link_cut[i]);
      if (f.crashed[i] && !crashed_[i]) {
        programs_[i].reset();  // the process is gone, with everything it knew
      } else if (!f.crashed[i] && crashed_[i]) {
        // Restarted: a fresh process, handshaking with the firmware again. It started once
        // with the same configuration, so it starts again; should it not, the run says so.
        if (Status started = StartStack(i); !started.ok() && status_.ok()) {
          status_ = std::move(started);
        }
      }
      crashed_[i] = f.crashed[i];
    }
  }

  const FaultState& faults() const { return schedule_.state(); }

  void SendCenterCommand(double t) {
    truck::CenterCommand c;
    if (outside_command_) {
      c = *outside_command_;  // a live run's centre, renumbered and stamped on the sim's clock
      c.sequence = ++center_sequence_;
      c.stamp = world_.clock().Now();
      network_.SendCommand(c, t);
      return;
    }
    const Scenario::Targets targets = scenario_.TargetsAt(t);
    c.sequence = ++center_sequence_;
    c.stamp = world_.clock().Now();
    c.target_speed_mps = targets.speed_mps;
    c.target_gap_m = targets.gap_m;
    c.emergency_stop = targets.emergency_stop || faults().center_estop;
    ever_stopped_ = ever_stopped_ || c.emergency_stop;
    c.clear_emergency_stop = ever_stopped_ && !c.emergency_stop;
    if (host_ != nullptr) {
      host_->OnCenter(c);
      return;
    }
    network_.SendCommand(c, t);
  }

  void Deliver(double t) {
    for (const PlatoonNetwork::Delivery& d : network_.TakeDue(t)) {
      truck::TruckProgram* program = programs_[d.to].get();
      if (program == nullptr) {
        continue;  // a crashed truck hears nothing
      }
      if (const auto* command = std::get_if<truck::CenterCommand>(&d.message)) {
        program->OnCenter(*command);
      } else {
        program->OnPlatoonState(std::get<truck::PlatoonState>(d.message));
      }
    }
  }

  Pose2 PreviewPoint(std::size_t i) const {
    const SimTruck& t = world_.truck(i);
    const double ahead = t.spec().lidar_forward_m + kPreviewAheadOfLidarM;
    const auto& s = t.state();
    return {s.rear_axle + ahead * UnitVector(s.tractor_heading_rad), s.tractor_heading_rad};
  }

  // The frame the truck's camera takes now; perception does not read it yet (ground-truth lane
  // estimates), but its cost is the simulator's and snapshots go in the report.
  void RenderCamera(std::size_t i, double t, double period_s) {
    if (cameras_.empty()) {
      return;
    }
    boxes_.clear();
    const Vec2 me = world_.truck(i).state().rear_axle;
    for (std::size_t j = 0; j < world_.size(); ++j) {
      // Beyond the floor's rendered extent nothing is drawn anyway.
      if (j != i && (world_.truck(j).state().rear_axle - me).Norm() < 10.0) {
        world_.truck(j).AppendSceneBoxes(boxes_);
      }
    }
    world_.AppendObstacleSceneBoxes(boxes_);
    const auto& s = world_.truck(i).state();
    const bool snapshot =
        std::any_of(scenario_.camera.snapshots_s.begin(), scenario_.camera.snapshots_s.end(),
                    [&](double at) { return at <= t && at > t - period_s; });
    // frames_[i] shares the pixels of the renderer's own frame (or of the frozen one): a fault
    // that changes them writes a frame of its own instead.
    if (faults().camera_freeze[i] && !frozen_[i].empty()) {
      frames_[i] = frozen_[i];  // the driver hands out the last frame again
    } else {
      frames_[i] = cameras_[i]->RenderFrame({s.rear_axle, s.tractor_heading_rad}, boxes_, snapshot);
    }
    if (faults().camera_freeze[i] && frozen_[i].empty()) {
      frozen_[i] = frames_[i].clone();
    } else if (!faults().camera_freeze[i]) {
      frozen_[i].release();
    }
    if (faults().camera_black[i]) {
      frames_[i] = cv::Mat::zeros(frames_[i].size(), CV_8UC1);
    }
    if (faults().camera_noise_dn[i] > 0.0) {
      cv::Mat noise(frames_[i].size(), CV_16SC1);
      sensor_noise_->fill(noise, cv::RNG::NORMAL, 0.0, faults().camera_noise_dn[i]);
      cv::Mat level;
      frames_[i].convertTo(level, CV_16SC1);
      level += noise;
      cv::Mat noisy;
      level.convertTo(noisy, CV_8UC1);  // saturates at 0 and 255
      frames_[i] = noisy;
    }
    ++record_.camera_frames;
    if (snapshot) {
      const cv::Mat& f = frames_[i];
      record_.snapshots.push_back({scenario_.trucks[i].name, t, f.cols, f.rows,
                                   std::vector<std::uint8_t>(f.datastart, f.dataend)});
    }
  }

  void FeedLane(std::size_t i, double t) {
    if (sensing_) {
      FeedPerceivedLane(i, t);
      return;
    }
    // Without rendered frames there is no camera to fail: a lane loss is perception's.
    programs_[i]->OnCamera({world_.clock().Now(), true});
    if (faults().lane_out[i]) {
      return;
    }
    const LanePoint p = road_.LocateInLane(PreviewPoint(i), lane_);
    truck::LaneEstimate lane;
    lane.preview_m = world_.truck(i).spec().lidar_forward_m + kPreviewAheadOfLidarM;
    lane.preview_error_m = p.lateral_error_m;
    lane.heading_error_rad = p.heading_error_rad;
    lane.curvature_per_m = p.curvature_per_m;
    lane.stamp = world_.clock().Now();
    programs_[i]->OnLane(lane);
  }

  void FeedPerceivedLane(std::size_t i, double t) {
    const double speed = static_cast<double>(world_.truck(i).plant().speed_mps());
    truck::TruckProgram& program = *programs_[i];
    const std::optional<truck::LaneEstimate> lane = program.OnFrame(
        frames_[i], world_.time_s(), world_.clock().Now(), speed, !faults().lane_out[i]);
    PerceptionMetrics& m = *record_.trucks[i].perception;
    PerceptionSums& sum = perception_sums_[i];
    ++m.frames;
    const bool healthy = program.perception()->health().healthy;
    if (!healthy && camera_healthy_[i]) {
      m.camera_unhealthy_s.push_back(t);
    }
    camera_healthy_[i] = healthy;
    if (!lane) {
      return;
    }
    ++m.lane_valid;
    const LanePoint truth = road_.LocateInLane(PreviewPoint(i), lane_);
    sum.lane_sq += std::pow(lane->preview_error_m - truth.lateral_error_m, 2);
    sum.heading_sq += std::pow(lane->heading_error_rad - truth.heading_error_rad, 2);
  }

  void FeedPerceivedTrailer(std::size_t i, LidarScan& scan) {
    if (faults().lidar_noise_m[i] > 0.0) {
      for (float& r : scan.ranges_m) {
        if (!std::isnan(r)) {
          r += static_cast<float>(sensor_noise_->gaussian(faults().lidar_noise_m[i]));
        }
      }
    }
    PerceptionMetrics& m = *record_.trucks[i].perception;
    ++m.scans;
    truck::TruckProgram& program = *programs_[i];
    const std::uint64_t rejected = program.perception()->scans_rejected();
    const std::optional<truck::TrailerEstimate> est = program.OnScan(
        scan.start_time_s, 0.0, scan.angle_step_rad, scan.ranges_m, world_.clock().Now());
    m.scans_rejected += program.perception()->scans_rejected() - rejected;
    if (i == 0 || !est) {
      return;
    }
    ++m.trailer_measured;
    perception_sums_[i].gap_sq += std::pow(est->gap_m - TrueGap(i), 2);
  }

  // The gap a perfect tracker reports: the preceding trailer's rear-face centre, ahead of
  // this truck's lidar along its heading.
  double TrueGap(std::size_t i) const {
    const SimTruck& me = world_.truck(i);
    const SimTruck& ahead = world_.truck(i - 1);
    const Vec2 face = ahead.body().TrailerRearFaceCentre(ahead.state());
    const Pose2 lidar = me.LidarPose();
    return (face - lidar.position).Dot(UnitVector(lidar.heading_rad));
  }

  // A perfect tracker's verdict on the preceding trailer.
  truck::TrailerEstimate TruePredecessor(std::size_t i) const {
    const SimTruck& ahead = world_.truck(i - 1);
    const Pose2 lidar = world_.truck(i).LidarPose();
    const Vec2 face = ahead.body().TrailerRearFaceCentre(ahead.state()) - lidar.position;
    truck::TrailerEstimate est;
    est.gap_m = face.Dot(UnitVector(lidar.heading_rad));
    est.lateral_m = face.Dot(LeftNormal(lidar.heading_rad));
    est.stamp = world_.clock().Now();
    return est;
  }

  // A perfect lidar's verdict on the leader's path: every obstacle's outline, seen whole, in
  // the swept path its perception would search (the curvature it drives, from its stack).
  std::optional<truck::TrailerEstimate> TrueObstacleAhead(std::size_t i) const {
    const Pose2 lidar = world_.truck(i).LidarPose();
    constexpr int kPointsPerEdge = 32;
    outline_.clear();
    for (const Box2& box : world_.ActiveObstacles()) {
      const auto corners = box.Corners();
      for (int k = 0; k < 4 * kPointsPerEdge; ++k) {
        const Vec2 a = corners[static_cast<std::size_t>(k / kPointsPerEdge)];
        const Vec2 b = corners[static_cast<std::size_t>((k / kPointsPerEdge + 1) % 4)];
        const double f = static_cast<double>(k % kPointsPerEdge) / kPointsPerEdge;
        const Vec2 r = a + f * (b - a) - lidar.position;
        perception::ScanPoint p;
        p.position = {r.Dot(UnitVector(lidar.heading_rad)), r.Dot(LeftNormal(lidar.heading_rad))};
        outline_.push_back(p);
      }
    }
    const double curvature =
        programs_[i] != nullptr ? programs_[i]->stack().state().path_curvature_per_m : 0.0;
    const std::optional<perception::PathObstacle> found = perception::NearestInSweptPath(
        outline_, curvature, LeaderSweptPath(world_.truck(i).spec()));
    if (!found) {
      return std::nullopt;
    }
    truck::TrailerEstimate est;
    est.gap_m = found->distance_m;
    est.lateral_m = found->offset_m;
    est.stamp = world_.clock().Now();
    return est;
  }

  void FeedTrailers() {
    for (std::size_t i = 0; i < programs_.size(); ++i) {
      // Every truck's scans are drained, so that a dropout discards rather than delays them.
      auto taken = world_.truck(i).TakeScans();
      if (sensing_) {
        if (!faults().lidar_out[i] && programs_[i] != nullptr) {
          for (LidarScan& scan : taken) {
            FeedPerceivedTrailer(i, scan);
          }
        }
        continue;
      }
      if (taken.empty() || faults().lidar_out[i] || programs_[i] == nullptr) {
        continue;
      }
      truck::LidarReport report;
      report.stamp = world_.clock().Now();
      report.ahead = i > 0 ? std::optional(TruePredecessor(i)) : TrueObstacleAhead(i);
      programs_[i]->OnLidar(report);
    }
  }

  double LateralError(Vec2 p) const { return road_.LocateInLane({p, 0.0}, lane_).lateral_error_m; }

  void Measure(double t) {
    const auto collisions = world_.Collisions();
    std::vector<bool> touching(programs_.size(), false);
    for (const auto& [a, b] : collisions) {
      touching[a] = touching[b] = true;
    }
    for (const std::size_t k : world_.ObstacleCollisions()) {
      touching[k] = true;
    }
    // Tracking errors count from the moment the whole platoon is first up (every stack in
    // NORMAL): before that the trucks stand, waiting for their inputs.
    if (!ready_) {
      ready_ = true;
      for (std::size_t i = 0; i < programs_.size(); ++i) {
        const std::optional<ProgramView> view = View(i);
        ready_ = ready_ && view && view->mode == truck::Mode::kNormal;
      }
      if (ready_) {
        record_.startup_s = t;
      }
    }
    for (std::size_t i = 0; i < programs_.size(); ++i) {
      TruckMetrics& m = record_.trucks[i];
      Sums& sum = sums_[i];
      const SimTruck& tr = world_.truck(i);
      const double lateral = LateralError(tr.state().rear_axle);
      sum.n += 1;
      if (ready_) {
        sum.lateral_sq += lateral * lateral;
        sum.lateral_n += 1;
        m.lateral_error_max_m = std::max(m.lateral_error_max_m, std::fabs(lateral));
      }
      // A wheel over the lane's edge: either axle's centre more than half the lane less half
      // the tractor from the centre line.
      const double front =
          LateralError(tr.state().rear_axle +
                       tr.spec().geometry.wheelbase_m * UnitVector(tr.state().tractor_heading_rad));
      const double margin = 0.5 * (lane_.width_m - tr.spec().geometry.tractor_width_m);
      const double lane_use = std::max(std::fabs(lateral), std::fabs(front)) / margin;
      m.final_lane_use = lane_use;
      m.final_speed_mps = static_cast<double>(tr.plant().speed_mps());
      const bool departed = lane_use > 1.0;
      if (departed && !departed_[i]) {
        m.lane_departures_s.push_back(t);
      }
      departed_[i] = departed;
      if (touching[i] && !colliding_[i]) {
        m.collisions_s.push_back(t);
      }
      colliding_[i] = touching[i];
      const double speed = static_cast<double>(tr.plant().speed_mps());
      m.speed_max_mps = std::max(m.speed_max_mps, speed);
      if (sum.n > 1) {
        m.decel_max_mps2 = std::max(m.decel_max_mps2, (sum.last_speed - speed) / kMetricsPeriodS);
      }
      sum.last_speed = speed;
      const std::optional<ProgramView> view = View(i);
      if (i > 0) {
        const double gap = TrueGap(i);
        m.min_gap_m = std::min(m.min_gap_m, gap);
        if (view && view->gap_reference_m > 0.0) {
          last_gap_reference_m_[i] = view->gap_reference_m;
        }
        if (last_gap_reference_m_[i] > 0.0) {
          m.min_gap_fraction = std::min(m.min_gap_fraction, gap / last_gap_reference_m_[i]);
        }
        if (ready_ && view) {
          const double error = gap - view->gap_reference_m;
          sum.gap_sq += error * error;
          sum.gap_n += 1;
          m.gap_error_max_m = std::max(m.gap_error_max_m, std::fabs(error));
          if (InManoeuvre(t)) {
            m.manoeuvre_gap_error_max_m = std::max(m.manoeuvre_gap_error_max_m, std::fabs(error));
          }
        }
      }
      const truck::Mode mode = view ? view->mode : truck::Mode::kSafeStop;
      if (sum.n == 1) {
        last_mode_[i] = mode;  // where it starts is not a change
      } else if (mode != last_mode_[i]) {
        m.mode_changes.push_back({t, last_mode_[i], mode, view ? view->cause : 0u});
        last_mode_[i] = mode;
      }
    }
  }

  void SampleAll(double t) {
    for (std::size_t i = 0; i < programs_.size(); ++i) {
      const SimTruck& tr = world_.truck(i);
      const std::optional<ProgramView> view = View(i);
      Sample s;
      s.t_s = t;
      s.x_m = tr.state().rear_axle.x_m;
      s.y_m = tr.state().rear_axle.y_m;
      s.heading_rad = tr.state().tractor_heading_rad;
      s.trailer_heading_rad = tr.state().trailer_heading_rad;
      s.speed_mps = static_cast<double>(tr.plant().speed_mps());
      s.speed_ref_mps = view ? view->reference_mps : 0.0;
      s.gap_m = i > 0 ? TrueGap(i) : kNan;
      s.gap_ref_m = i > 0 && view && view->gap_reference_m > 0.0 ? view->gap_reference_m : kNan;
      s.lateral_error_m = LateralError(tr.state().rear_axle);
      s.trailer_lateral_error_m = LateralError(tr.body().TrailerAxle(tr.state()));
      s.steer_cmd_rad = view ? view->steer_rad : 0.0;
      s.steer_rad = static_cast<double>(tr.plant().steering_rad());
      s.mode = view ? view->mode : truck::Mode::kSafeStop;
      s.faults = view ? view->faults : 0u;
      s.in_curve = road_.LocateInLane({tr.state().rear_axle, 0.0}, lane_).in_curve;
      record_.samples[i].push_back(s);
    }
  }

  void Finish() {
    for (std::size_t i = 0; i < programs_.size(); ++i) {
      TruckMetrics& m = record_.trucks[i];
      const Sums& sum = sums_[i];
      m.lateral_error_rms_m = sum.lateral_n > 0 ? std::sqrt(sum.lateral_sq / sum.lateral_n) : 0.0;
      m.gap_error_rms_m = sum.gap_n > 0 ? std::sqrt(sum.gap_sq / sum.gap_n) : 0.0;
      if (i == 0 || !std::isfinite(m.min_gap_fraction)) {
        m.min_gap_fraction = 0.0;
      }
      if (i == 0) {
        m.min_gap_m = 0.0;
      }
      if (m.perception) {
        const PerceptionSums& p = perception_sums_[i];
        const auto valid = static_cast<double>(m.perception->lane_valid);
        const auto measured = static_cast<double>(m.perception->trailer_measured);
        m.perception->lane_error_rms_m = valid > 0 ? std::sqrt(p.lane_sq / valid) : 0.0;
        m.perception->heading_error_rms_rad = valid > 0 ? std::sqrt(p.heading_sq / valid) : 0.0;
        m.perception->gap_error_rms_m = measured > 0 ? std::sqrt(p.gap_sq / measured) : 0.0;
      }
    }
    const auto ratio = [](double mine, double ahead) { return ahead > 0.0 ? mine / ahead : 0.0; };
    const bool manoeuvres = !Manoeuvres().empty();
    for (std::size_t i = 2; i < programs_.size(); ++i) {
      const TruckMetrics& ahead = record_.trucks[i - 1];
      const TruckMetrics& me = record_.trucks[i];
      record_.peak_gap_error_ratios.push_back(ratio(me.gap_error_max_m, ahead.gap_error_max_m));
      record_.string_stability_ratios.push_back(
          manoeuvres ? ratio(me.manoeuvre_gap_error_max_m, ahead.manoeuvre_gap_error_max_m)
                     : record_.peak_gap_error_ratios.back());
    }
    // The leader's curve intervals in time, from its samples.
    const auto& lv = record_.samples.front();
    for (std::size_t k = 0; k < lv.size(); ++k) {
      if (lv[k].in_curve && (k == 0 || !lv[k - 1].in_curve)) {
        record_.leader_curve_intervals_s.emplace_back(lv[k].t_s, lv.back().t_s);
      } else if (!lv[k].in_curve && k > 0 && lv[k - 1].in_curve) {
        record_.leader_curve_intervals_s.back().second = lv[k].t_s;
      }
    }
  }

  // The intervals in which the centre's targets change (a step or a ramp after t 0), each
  // extended by the settling time.
  std::vector<std::pair<double, double>> Manoeuvres() const {
    std::vector<std::pair<double, double>> out;
    for (std::size_t k = 1; k < scenario_.schedule.size(); ++k) {
      const ScheduleStep& s = scenario_.schedule[k];
      if (s.speed_mps || s.gap_m) {
        out.emplace_back(s.t_s, s.t_s + s.ramp_s + kManoeuvreSettleS);
      }
    }
    return out;
  }
  bool InManoeuvre(double t) const {
    for (const auto& [from, to] : manoeuvres_) {
      if (t >= from && t <= to) {
        return true;
      }
    }
    return false;
  }

  struct Sums {
    double lateral_sq = 0.0;
    double gap_sq = 0.0;
    double n = 0.0;
    double lateral_n = 0.0;
    double gap_n = 0.0;
    double last_speed = 0.0;
  };

  struct PerceptionSums {
    double lane_sq = 0.0;
    double heading_sq = 0.0;
    double gap_sq = 0.0;
  };

  Status status_;
  const Scenario& scenario_;
  const Road& road_;
  const Lane& lane_;
  World world_;
  PlatoonNetwork network_;
  TruckHost* host_;
  std::vector<std::unique_ptr<truck::TruckProgram>> programs_;
  // With a recording: each truck's file, which its program writes through.
  std::vector<std::unique_ptr<truck::FileRecordSink>> sinks_;
  bool sensing_ = false;  // perception on rendered frames and simulated scans
  std::unique_ptr<PaintMap> paint_;
  std::unique_ptr<FloorTexture> floor_;      // one floor, seen by every camera
  std::unique_ptr<FloorTexture> far_floor_;  // and the same where it is far from them
  std::vector<std::unique_ptr<CameraRenderer>> cameras_;
  std::vector<cv::Mat> frames_;
  std::vector<SceneBox> boxes_;
  mutable std::vector<perception::ScanPoint> outline_;  // TrueObstacleAhead's scratch
  std::vector<bool> crashed_;
  FaultSchedule schedule_;
  std::vector<TruckProgress> progress_;
  std::vector<ArcLengthUnwrapper> unwrappers_;
  std::vector<PerceptionSums> perception_sums_;
  std::vector<bool> camera_healthy_;
  std::vector<cv::Mat> frozen_;
  std::optional<cv::RNG> sensor_noise_;
  std::uint32_t center_sequence_ = 0;
  std::optional<truck::CenterCommand> outside_command_;
  bool ever_stopped_ = false;
  bool ready_ = false;
  std::vector<std::pair<double, double>> manoeuvres_ = Manoeuvres();
  RunRecord record_;
  std::vector<truck::Mode> last_mode_;
  std::vector<bool> colliding_;
  std::vector<bool> departed_;
  std::vector<double> last_gap_reference_m_ = std::vector<double>(scenario_.trucks.size(), 0.0);
  std::vector<Sums> sums_;
};

}  // namespace

Status CheckServable(const Scenario& scenario) {
  for (const FaultSpec& f : scenario.faults) {
    if (f.kind == FaultKind::kV2vLoss || f.kind == FaultKind::kV2vDelay ||
        f.kind == FaultKind::kJetsonCrash) {
      return Status(StatusCode::kInvalidArgument,
                    scenario.file + ": faults: " + f.truck +
                        ": a served run cannot inject V2V or Jetson faults (the network and the "
                        "processes are outside it: scripts/distributed-sim.sh injects loss and "
                        "blackouts)");
    }
  }
  return Status::Ok();
}

Result<TruckProgramSpec> ProgramSpecFor(const Scenario& scenario, std::size_t index) {
  TruckProgramSpec spec;
  spec.stack = truck::TruckStackConfig::ForTruck(scenario.trucks[index].id);
  // The truck ahead in the scenario, whatever the ids.
  spec.stack.predecessor_id = index > 0 ? scenario.trucks[index - 1].id : spec.stack.truck_id;
  spec.stack.LimitSpeed(scenario.max_speed_mps);
  spec.stack.gap.time_gap_s = scenario.time_gap_s;
  if (scenario.camera.render && scenario.perception.mode == PerceptionMode::kSensors) {
    const TruckSpec truck =
        TruckSpec::ForTruck(scenario.trucks[index].id, scenario.trucks[index].name);
    spec.perception = PerceptionOf(scenario, CameraConfigFor(scenario, index), truck, index == 0);
  }
  // Without perception the perception sections are read for their errors only.
  truck::TruckPerceptionConfig unused;
  if (Status s =
          scenario.ApplyParams(index, spec.stack, spec.perception ? *spec.perception : unused);
      !s.ok()) {
    return s;
  }
  return spec;
}

std::string RecordingPath(const std::string& dir, const std::string& truck_name) {
  return (std::filesystem::path(dir) / (truck_name + ".cyrec")).string();
}

void KeepImageWorkOnTheCallingThread() {
  cv::setNumThreads(0);
}

namespace {

struct RoadAndLane {
  const Road* road = nullptr;
  const Lane* lane = nullptr;
};

Result<RoadAndLane> FindRoadAndLane(const Scenario& scenario, const Track& track) {
  const std::string road_id = scenario.road.empty() ? track.roads().front().id() : scenario.road;
  const Road* road = track.FindRoad(road_id);
  if (road == nullptr) {
    return Status(StatusCode::kInvalidArgument,
                  scenario.file + ": road: the track has no road '" + road_id + "'");
  }
  const Lane* lane = road->FindLane(scenario.lane);
  if (lane == nullptr) {
    return Status(StatusCode::kInvalidArgument, scenario.file + ": lane: road '" + road_id +
                                                    "' has no lane '" + scenario.lane + "'");
  }
  return RoadAndLane{road, lane};
}

std::string Metres(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f m", v);
  return buffer;
}

Status CheckFits(const Scenario& scenario, const Road& road) {
  const std::vector<double> starts = StartArcLengths(scenario);
  const TractorTrailerGeometry lead =
      TruckSpec::ForTruck(scenario.trucks.front().id, scenario.trucks.front().name).geometry;
  const TractorTrailerGeometry tail =
      TruckSpec::ForTruck(scenario.trucks.back().id, scenario.trucks.back().name).geometry;
  const double nose_m = starts.front() + lead.wheelbase_m + lead.tractor_front_m;
  const double tail_m =
      starts.back() - (tail.trailer_length_m + tail.hitch_offset_m + tail.trailer_rear_m);
  const double length_m = nose_m - tail_m;
  const std::string platoon = std::to_string(scenario.trucks.size()) + " trucks at a " +
                              Metres(scenario.initial_gap_m) + " gap are " + Metres(length_m) +
                              " long";
  if (road.closed()) {
    if (length_m + scenario.initial_gap_m > road.length_m()) {
      return Status(StatusCode::kInvalidArgument, scenario.file + ": trucks: " + platoon +
                                                      ", and with the gap to the leader " +
                                                      "do not fit the " + Metres(road.length_m()) +
                                                      " lap of road '" + road.id() + "'");
    }
  } else if (tail_m < 0.0 || nose_m > road.length_m()) {
    return Status(StatusCode::kInvalidArgument,
                  scenario.file + ": start_s_m: " + platoon + " and reach from " + Metres(tail_m) +
                      " to " + Metres(nose_m) + " along road '" + road.id() +
                      "', which runs from 0 to " + Metres(road.length_m()));
  }
  return Status::Ok();
}

}  // namespace

Status PlatoonFit::Check(const Scenario& scenario) {
  auto it = tracks_.find(scenario.track_file);
  if (it == tracks_.end()) {
    Result<Track> track = Track::Load(scenario.track_file);
    if (!track.ok()) {
      return track.status();
    }
    it = tracks_.emplace(scenario.track_file, std::move(track).value()).first;
  }
  Result<RoadAndLane> found = FindRoadAndLane(scenario, it->second);
  if (!found.ok()) {
    return found.status();
  }
  return CheckFits(scenario, *found->road);
}

Result<RunRecord> RunScenario(const Scenario& scenario, const RunOptions& options) {
  Result<Track> track = Track::Load(scenario.track_file);
  if (!track.ok()) {
    return track.status();
  }
  // The road and lane live in the world's copy of the track; find them there once it exists.
  Result<RoadAndLane> found = FindRoadAndLane(scenario, *track);
  if (!found.ok()) {
    return found.status();
  }
  const Road* road = found->road;
  const Lane* lane = found->lane;
  if (Status fits = CheckFits(scenario, *road); !fits.ok()) {
    return fits;
  }
  // Copies: the world takes the track by value.
  const Road road_copy = *road;
  const Lane lane_copy = *lane;
  Run run(scenario, std::move(track).value(), road_copy, lane_copy, options);
  if (!run.status().ok()) {
    return run.status();
  }
  RunRecord record = run.Execute(options);
  if (!run.status().ok()) {
    return run.status();  // a recording that could not be written
  }
  return record;
}

double FarFloorFrom(const CameraConfig& camera) {
  const perception::BirdsEyeCalibration view;  // as PerceptionOf leaves it
  return std::hypot(view.far_m - camera.mount.forward_m, view.half_width_m) + 0.3;
}

}  // namespace cyclops::sim
