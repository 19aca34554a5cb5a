#include "cyclops/truck/truck_stack.hpp"

#include <algorithm>
#include <cmath>

#include "cyclops/common/clock.hpp"

namespace cyclops::truck {
namespace {

constexpr std::size_t kTransitionLog = 256;

}  // namespace

TruckStackConfig TruckStackConfig::ForTruck(std::uint32_t id) {
  TruckStackConfig c;
  c.truck_id = id;
  c.predecessor_id = id > 0 ? id - 1 : 0;
  c.lane_keeping = control::LaneKeepingParams::OriginalTruck(id);
  c.link.expected_truck_id = id;
  // The trucks' ESCs cannot brake: at neutral the truck coasts (a lag of about 0.8 s), which
  // from top speed averages some 0.75 m/s^2 and is far less near standstill. Planned at
  // 0.5 m/s^2 with the standoff, the stopping distance is an upper bound at every speed.
  c.braking.brake_decel_mps2 = 0.5;
  c.braking.comfort_decel_mps2 = 0.3;
  c.braking.standoff_m = 0.3;
  return c;
}

TruckStack::TruckStack(TruckStackConfig config, ByteStream& link, const Clock& clock)
    : config_(std::move(config)),
      clock_(clock),
      link_(link, clock, config_.link),
      lane_keeping_(config_.lane_keeping),
      trailer_follow_(config_.trailer_follow, config_.geometry),
      path_(config_.path_memory, config_.geometry),
      gap_(config_.gap, config_.limits),
      profile_(config_.profile, config_.limits),
      braking_(config_.braking, config_.limits),
      supervisor_(config_.supervisor),
      predecessor_link_(config_.predecessor_link, ToSeconds(config_.predecessor_timeout)),
      predecessor_latency_(config_.predecessor_latency) {
  state_.truck_id = config_.truck_id;
  state_.mode = Mode::kSafeStop;
}

double TruckStack::measured_speed_mps() const {
  const auto& t = link_.telemetry();
  return t ? static_cast<double>(t->message.speed_mps) : 0.0;
}

void TruckStack::OnLidar(const LidarReport& report) {
  lidar_stamp_ = report.stamp;
  if (report.ahead) {
    ahead_ = report.ahead;
    ahead_pending_ = true;  // taken into the gap controller with this cycle's gap reference
  }
}

void TruckStack::OnPlatoonState(const PlatoonState& state) {
  if (state.truck_id == config_.truck_id) {
    return;
  }
  const bool from_predecessor = !config_.leader() && state.truck_id == config_.predecessor_id;
  if (from_predecessor) {
    // Every delivery, late and repeated ones too: the link's loss is what never arrives.
    predecessor_link_.OnSample(state.sequence, ToSeconds(clock_.Now()));
    predecessor_latency_.OnSample(ToSeconds(clock_.Now() - state.stamp));
  }
  // Late or repeated deliveries (the network may reorder) never replace a newer state.
  auto member = std::find_if(members_.begin(), members_.end(),
                             [&](const Member& m) { return m.id == state.truck_id; });
  if (member == members_.end()) {
    members_.push_back({state.truck_id, state.sequence, state.stop_platoon});
  } else if (state.sequence <= member->sequence) {
    return;
  } else {
    member->sequence = state.sequence;
    // A request stands until the member itself withdraws it: a truck that asked and then fell
    // silent (crashed, cut off) has not said it is well again.
    member->stop_platoon = state.stop_platoon;
  }
  if (from_predecessor) {
    predecessor_ = state;
    predecessor_received_ = clock_.Now();
  }
}

std::vector<std::uint32_t> TruckStack::stop_requesters() const {
  std::vector<std::uint32_t> ids;
  for (const Member& m : members_) {
    if (m.stop_platoon) {
      ids.push_back(m.id);
    }
  }
  return ids;
}

void TruckStack::OnCenter(const CenterCommand& command) {
  if (center_ && command.sequence <= center_->sequence) {
    return;
  }
  center_ = command;
  center_received_ = clock_.Now();
  if (command.emergency_stop) {
    estop_latched_ = true;
  } else if (command.clear_emergency_stop) {
    estop_latched_ = false;
  }
}

bool TruckStack::Fresh(const std::optional<TimePoint>& stamp, Duration timeout,
                       TimePoint now) const {
  return stamp && now - *stamp <= timeout;
}

control::SupervisorInputs TruckStack::Monitor(TimePoint now, double speed_mps) {
  control::SupervisorInputs in;
  in.leader = config_.leader();
  in.camera_healthy =
      camera_ && camera_->healthy && Fresh(camera_->stamp, config_.camera_timeout, now);
  in.lane_fresh = lane_ && lane_->confidence >= config_.min_lane_confidence &&
                  Fresh(lane_->stamp, config_.lane_timeout, now);
  in.lidar_fresh = Fresh(lidar_stamp_, config_.lidar_timeout, now);
  const bool ahead_fresh =
      in.lidar_fresh && ahead_ && Fresh(ahead_->stamp, config_.trailer_timeout, now);
  in.trailer_fresh = !in.leader && ahead_fresh;
  in.predecessor_fresh =
      !in.leader && Fresh(predecessor_received_, config_.predecessor_timeout, now);
  in.predecessor_lossy = in.predecessor_fresh && predecessor_link_.lossy();
  in.predecessor_late = in.predecessor_fresh && predecessor_latency_.late();
  in.predecessor_stale = in.predecessor_fresh && predecessor_latency_.stale();
  in.predecessor_emergency = in.predecessor_fresh && predecessor_->mode == Mode::kEmergencyStop;
  in.platoon_stop_requested =
      std::any_of(members_.begin(), members_.end(), [](const Member& m) { return m.stop_platoon; });
  in.link_connected = link_.state() == comms::LinkState::kConnected;
  in.center_fresh = Fresh(center_received_, config_.center_timeout, now);
  in.center_emergency_stop = estop_latched_;
  if (in.leader) {
    // Emergency braking sees only what a fresh scan shows; a stale lidar is the supervisor's.
    std::optional<double> obstacle_m;
    if (ahead_fresh) {
      obstacle_m = ahead_->gap_m;
    }
    braking_decision_ = braking_.Assess(obstacle_m, speed_mps);
    in.obstacle_brake = braking_decision_.brake;
  }
  in.shutdown = shutdown_;
  in.speed_mps = speed_mps;
  in.commanded_mps = reference_mps_;
  return in;
}

double TruckStack::Longitudinal(TimePoint now, double dt_s, double speed_mps, double target_gap_m) {
  const control::SupervisorDecision& d = decision_;
  // The gap reference, moved towards its target at a bounded rate.
  const double gap_target = target_gap_m > 0.0
                                ? gap_.GapReference(target_gap_m, speed_mps) * d.gap_factor
                                : gap_reference_m_;
  if (speed_mps < config_.supervisor.standstill_mps) {
    gap_reference_m_ = gap_target;  // standing, a new spacing is no manoeuvre
  } else {
    const double step = config_.gap_reference_rate_mps * dt_s;
    gap_reference_m_ += std::clamp(gap_target - gap_reference_m_, -step, step);
  }
  if (ahead_pending_ && !config_.leader()) {
    gap_.OnGap(ahead_->gap_m, gap_reference_m_, ToSeconds(ahead_->stamp), speed_mps);
  }
  ahead_pending_ = false;

  // Cut off from its firmware, the truck is being stopped by the firmware's watchdog, not by
  // anything it could command: it says 0 so that the follower's feed-forward does not plan on
  // a gentler stop than the one happening.
  if (d.stop == control::StopKind::kEmergency || (d.faults & kFaultFirmwareLink) != 0) {
    profile_.Hold(0.0);
    return 0.0;
  }
  double reference = 0.0;
  if (config_.leader()) {
    const double target = center_ ? center_->target_speed_mps : 0.0;
    reference =
        d.stop == control::StopKind::kNone ? profile_.Step(target, dt_s) : profile_.reference_mps();
    reference = std::min(reference, braking_decision_.speed_limit_mps);
  } else if ((d.faults & kFaultTrailerLost) != 0) {
    reference = 0.0;
  } else {
    // Without V2V the predecessor's reference is what the lidar shows (its speed, and how fast
    // it slows). Planning on 0 instead brakes the follower towards a stop and opens a gap wider
    // than the one it means to keep, which in a curve takes the trailer out of the tracker's
    // lane gate.
    const double sensed = gap_.SensedPredecessorReference(config_.predecessor_stop_lag_s);
    double feed_forward = d.feed_forward ? predecessor_->reference_mps : sensed;
    const double silent_s = ToSeconds(now - *predecessor_received_);
    const double late_s = ToSeconds(config_.predecessor_late);
    if (d.feed_forward && silent_s > late_s) {
      // Its states have stopped coming: the first sign of a crashed Jetson or a cut cable,
      // whose firmware cuts the throttle, and a truck that coasts slows faster than one that
      // follows it on its speed. Plan on its throttle being cut too, so that the follower
      // coasts with it, until the lidar has had the scans to tell; then on what the lidar
      // shows. A link that is only lossy costs a moment's coasting.
      const double confirm_s = ToSeconds(config_.predecessor_confirm);
      feed_forward = silent_s <= late_s + confirm_s ? 0.0 : std::min(feed_forward, sensed);
    }
    reference = gap_.Reference(feed_forward);
  }
  if (d.stop == control::StopKind::kControlled) {
    // Down at the stop's rate, and never faster than the gap allows.
    reference = std::min(reference, std::max(reference_mps_ - d.stop_decel_mps2 * dt_s, 0.0));
  }
  if (config_.leader()) {
    profile_.Hold(reference);  // a limit or a stop is where the profile resumes from
  }
  return reference;
}

void TruckStack::Lateral(double dt_s, double speed_mps) {
  switch (decision_.lateral) {
    case control::LateralSource::kLaneKeeping: {
      const control::LaneKeepingOutput out =
          lane_keeping_.Update(lane_->preview_error_m, lane_->heading_error_rad, speed_mps, dt_s);
      steer_rad_ = out.steer_rad;
      lane_keeping_error_m_ = out.lateral_error_m;
      trailer_follow_.Reset(steer_rad_);
      return;
    }
    case control::LateralSource::kTrailerFollow: {
      control::TrailerFollowInput in;
      in.gap_m = ahead_->gap_m;
      in.lateral_m = ahead_->lateral_m;
      // The predecessor's own curvature tells how far inside its path its trailer runs.
      in.path_curvature_per_m = decision_.feed_forward ? predecessor_->path_curvature_per_m : 0.0;
      steer_rad_ = trailer_follow_.Update(in, dt_s).steer_rad;
      lane_keeping_.Reset(steer_rad_);
      return;
    }
    case control::LateralSource::kLastPath:
      lane_keeping_.Reset(steer_rad_);
      if (path_.known()) {
        steer_rad_ = path_.Steer();
      } else {
        // Nothing to steer by: ease the wheels straight.
        steer_rad_ = lane_keeping_.Update(0.0, 0.0, speed_mps, dt_s).steer_rad;
      }
      trailer_follow_.Reset(steer_rad_);
      return;
  }
}

bool TruckStack::shutdown_acknowledged() const {
  const auto& t = link_.telemetry();
  return shutdown_ && t && t->message.mode != cyclops_link_Mode_MODE_ARMED &&
         static_cast<double>(t->message.speed_mps) < config_.supervisor.standstill_mps;
}

void TruckStack::Actuate(double reference_mps) {
  if (shutdown_) {
    // Stopped: no more commands, and the firmware's watchdog disarms it.
    if (!drive_released_ && reference_mps <= 0.0 &&
        measured_speed_mps() < config_.supervisor.standstill_mps) {
      link_.ReleaseDrive();
      drive_released_ = true;
    }
    if (drive_released_) {
      return;
    }
  }
  if (decision_.mode == Mode::kEmergencyStop) {
    if (!link_estopped_) {
      link_.EmergencyStop();
      link_estopped_ = true;
    }
  } else {
    if (link_estopped_) {
      link_.ClearEmergencyStop();
      link_estopped_ = false;
    }
    if (!shutdown_ && link_.state() == comms::LinkState::kConnected && !link_.arm_pending() &&
        reference_mps > 0.0 && link_.telemetry() &&
        link_.telemetry()->message.mode != cyclops_link_Mode_MODE_ARMED) {
      link_.Arm();
    }
  }
  link_.SetDriveSetpoint(static_cast<float>(reference_mps), static_cast<float>(steer_rad_));
  // Should this program fall silent now, the firmware steers the rest of the way by this.
  link_.SetStopPath(path_.StopPath(), config_.path_memory.plan_step_m);
}

void TruckStack::Remember(TimePoint now, double dt_s, double speed_mps) {
  const auto& t = link_.telemetry();
  // The servo's own angle where the firmware reports it, else what was commanded.
  const double wheel_rad = t ? static_cast<double>(t->message.steering_rad) : steer_rad_;
  path_.Advance(speed_mps * dt_s, wheel_rad);
  const bool camera_healthy = !camera_ || camera_->healthy;
  if (camera_was_healthy_ && !camera_healthy) {
    path_.ForgetSince(ToSeconds(now - config_.camera_fault_latency));
  }
  camera_was_healthy_ = camera_healthy;
  if (lane_ && camera_healthy && lane_->confidence >= config_.min_lane_confidence &&
      lane_->stamp != remembered_lane_) {
    const double age_s = std::max(0.0, ToSeconds(now - lane_->stamp));
    path_.OnLane(lane_->preview_m, lane_->preview_error_m, lane_->heading_error_rad,
                 lane_->curvature_per_m, ToSeconds(lane_->stamp), speed_mps * age_s);
    remembered_lane_ = lane_->stamp;
  }
}

void TruckStack::ControlStep(double dt_s) {
  const TimePoint now = clock_.Now();
  const double speed = measured_speed_mps();
  Remember(now, dt_s, speed);

  // The targets: the leader's from the centre, a follower's relayed by its predecessor.
  // Until they reach it, a truck publishes no targets (a zero gap), and the truck behind does
  // not start on a default.
  double target_gap = 0.0;
  double target_speed = 0.0;
  if (config_.leader()) {
    if (center_) {
      target_gap = center_->target_gap_m;
      target_speed = center_->target_speed_mps;
    }
  } else if (predecessor_) {
    target_gap = predecessor_->target_gap_m;
    target_speed = predecessor_->target_speed_mps;
  }
  const bool targets_known = target_gap > 0.0;

  control::SupervisorInputs inputs = Monitor(now, speed);
  // A predecessor that has no targets yet is not yet one to follow.
  inputs.predecessor_fresh = inputs.predecessor_fresh && targets_known;
  decision_ = supervisor_.Step(inputs, ToSeconds(now), dt_s);
  if (decision_.transition) {
    if (transitions_.size() == kTransitionLog) {
      transitions_.erase(transitions_.begin());
    }
    transitions_.push_back(*decision_.transition);
  }
  const double reference = Longitudinal(now, dt_s, speed, target_gap);
  reference_mps_ = reference;
  Lateral(dt_s, speed);
  Actuate(reference);

  // To the platoon.
  state_.sequence += 1;
  state_.stamp = now;
  state_.mode = decision_.mode;
  state_.faults = decision_.faults;
  state_.cause = decision_.cause;
  state_.speed_mps = speed;
  state_.reference_mps = reference;
  state_.gap_m = ahead_ && !config_.leader() ? ahead_->gap_m : 0.0;
  state_.gap_reference_m = config_.leader() ? 0.0 : gap_reference_m_;
  // Where the truck has driven over the path it saw, the path alongside its axle; before then
  // (starting out), carried back from the fresh lane estimate.
  state_.lane_offset_m = path_.OffsetHere();
  if (!state_.lane_offset_m && inputs.lane_fresh) {
    state_.lane_offset_m = lane_->RearAxleOffsetM();
  }
  state_.lane_keeping_error_m = decision_.lateral == control::LateralSource::kLaneKeeping
                                    ? std::optional(lane_keeping_error_m_)
                                    : std::nullopt;
  state_.target_speed_mps = target_speed;
  state_.target_gap_m = target_gap;
  state_.path_curvature_per_m = decision_.lateral == control::LateralSource::kLaneKeeping
                                    ? lane_->curvature_per_m
                                    : std::tan(steer_rad_) / config_.geometry.wheelbase_m;
  state_.stop_platoon = decision_.request_platoon_stop;
}

}  // namespace cyclops::truck

namespace cyclops::truck {
namespace {

using P = TruckStackConfig;

// The truck's identity and V_r^max are not rows: the truck file's truck_id and the platoon's
// limits set them.
const ParamSpec<P> kRows[] = {
    {"lane_timeout_s", [](P& p) -> Duration& { return p.lane_timeout; }, "s", 0.0, 60.0,
     "an older lane estimate is stale", 1.0, ParamBounds::kOpenMin},
    {"camera_timeout_s", [](P& p) -> Duration& { return p.camera_timeout; }, "s", 0.0, 60.0,
     "an older camera report is stale", 1.0, ParamBounds::kOpenMin},
    {"camera_fault_latency_s", [](P& p) -> Duration& { return p.camera_fault_latency; }, "s", 0.0,
     60.0, "camera health's longest latency: the lane seen in it is forgotten on a fault", 1.0,
     ParamBounds::kOpenMin},
    {"lidar_timeout_s", [](P& p) -> Duration& { return p.lidar_timeout; }, "s", 0.0, 60.0,
     "an older lidar report is stale", 1.0, ParamBounds::kOpenMin},
    {"trailer_timeout_s", [](P& p) -> Duration& { return p.trailer_timeout; }, "s", 0.0, 60.0,
     "an older trailer track is stale", 1.0, ParamBounds::kOpenMin},
    {"predecessor_timeout_s", [](P& p) -> Duration& { return p.predecessor_timeout; }, "s", 0.0,
     60.0, "the predecessor's V2V silent this long is lost", 1.0, ParamBounds::kOpenMin},
    {"predecessor_late_s", [](P& p) -> Duration& { return p.predecessor_late; }, "s", 0.0, 60.0,
     "silent this long, the predecessor may have stopped on its own", 1.0, ParamBounds::kOpenMin},
    {"predecessor_confirm_s", [](P& p) -> Duration& { return p.predecessor_confirm; }, "s", 0.0,
     60.0, "coasting on that assumption this long before the lidar says", 1.0,
     ParamBounds::kOpenMin},
    {"center_timeout_s", [](P& p) -> Duration& { return p.center_timeout; }, "s", 0.0, 60.0,
     "the control centre silent this long is lost", 1.0, ParamBounds::kOpenMin},
    {"predecessor_stop_lag_s", [](P& p) -> double& { return p.predecessor_stop_lag_s; }, "s", 0.0,
     10.0, "a coasting truck's speed follows its reference with this time constant", 1.0,
     ParamBounds::kOpenMin},
    {"min_lane_confidence", [](P& p) -> double& { return p.min_lane_confidence; }, "", 0.0, 1.0,
     "a less confident lane estimate is not used"},
    {"gap_reference_rate_mps", [](P& p) -> double& { return p.gap_reference_rate_mps; }, "m/s", 0.0,
     10.0, "the gap reference moves at most this fast", 1.0, ParamBounds::kOpenMin},
};

const ParamTable<P> kTable{"truck_stack", kRows};

}  // namespace

const ParamTable<TruckStackConfig>& TruckStackParamTable() {
  return kTable;
}

}  // namespace cyclops::truck
