#include "cyclops/truck/truck_stack.hpp"

#include <algorithm>
#include <cmath>

namespace cyclops::truck {
namespace {

constexpr double kStandstillMps = 0.05;

double Seconds(TimePoint t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

}  // namespace

TruckStackConfig TruckStackConfig::ForTruck(std::uint32_t id) {
  TruckStackConfig c;
  c.truck_id = id;
  c.lane_keeping = control::LaneKeepingParams::OriginalTruck(id);
  c.link.expected_truck_id = id;
  return c;
}

TruckStack::TruckStack(TruckStackConfig config, ByteStream& link, const Clock& clock)
    : config_(std::move(config)),
      clock_(clock),
      link_(link, clock, config_.link),
      lane_keeping_(config_.lane_keeping),
      gap_(config_.gap),
      profile_(config_.profile) {
  state_.truck_id = config_.truck_id;
}

double TruckStack::measured_speed_mps() const {
  const auto& t = link_.telemetry();
  return t ? static_cast<double>(t->message.speed_mps) : 0.0;
}

void TruckStack::OnTrailer(const TrailerEstimate& trailer) {
  trailer_ = trailer;
  trailer_pending_ = true;  // taken into the gap controller with this cycle's gap reference
}

void TruckStack::OnPredecessor(const PlatoonState& state) {
  // Late or repeated deliveries (the network may reorder) never replace a newer state.
  if (predecessor_ && state.sequence <= predecessor_->sequence) {
    return;
  }
  predecessor_ = state;
  predecessor_received_ = clock_.Now();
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

std::uint32_t TruckStack::Faults(TimePoint now) const {
  std::uint32_t faults = kFaultNone;
  if (link_.state() != comms::LinkState::kConnected) {
    faults |= kFaultFirmwareLink;
  }
  if (!Fresh(lane_ ? std::optional(lane_->stamp) : std::nullopt, config_.lane_timeout, now)) {
    faults |= kFaultLaneLost;
  }
  if (estop_latched_) {
    faults |= kFaultEmergencyStop;
  }
  if (config_.leader()) {
    if (!Fresh(center_received_, config_.center_timeout, now)) {
      faults |= kFaultCenterLost;
    }
    return faults;
  }
  if (!Fresh(trailer_ ? std::optional(trailer_->stamp) : std::nullopt, config_.trailer_timeout,
             now)) {
    faults |= kFaultTrailerLost;
  }
  if (!Fresh(predecessor_received_, config_.predecessor_timeout, now)) {
    faults |= kFaultPredecessorLost;
  } else {
    if (predecessor_->stop_platoon) {
      faults |= kFaultPlatoonStop;
    }
    if (predecessor_->mode == Mode::kEmergencyStop) {
      faults |= kFaultEmergencyStop;
    }
  }
  return faults;
}

double TruckStack::LeaderReference(double dt_s, bool stopping) {
  const double target = stopping || !center_ ? 0.0 : center_->target_speed_mps;
  if (stopping) {
    // The controlled stop decelerates at its own rate, not the comfort ramp's.
    profile_.Hold(std::max(profile_.reference_mps() - config_.safe_stop_decel_mps2 * dt_s, 0.0));
    return profile_.reference_mps();
  }
  return profile_.Step(target, dt_s);
}

double TruckStack::FollowerReference(bool sensor_only) {
  const double feed_forward = sensor_only || !predecessor_ ? 0.0 : predecessor_->reference_mps;
  return gap_.Reference(feed_forward);
}

void TruckStack::ControlStep(double dt_s) {
  const TimePoint now = clock_.Now();
  const std::uint32_t faults = Faults(now);
  const double speed = measured_speed_mps();

  // The targets: the leader's from the centre, a follower's relayed by its predecessor.
  double target_gap = 1.2;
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

  constexpr std::uint32_t kStopFaults = kFaultLaneLost | kFaultTrailerLost | kFaultFirmwareLink |
                                        kFaultCenterLost | kFaultPlatoonStop;
  if ((faults & kStopFaults) != 0) {
    safe_stop_latched_ = true;
  } else if (safe_stop_latched_ && speed < kStandstillMps &&
             (faults & kFaultPredecessorLost) == 0) {
    safe_stop_latched_ = false;  // stopped, and every input is there
  }
  Mode mode = Mode::kNormal;
  if ((faults & kFaultEmergencyStop) != 0) {
    mode = Mode::kEmergencyStop;
  } else if (safe_stop_latched_) {
    mode = Mode::kSafeStop;
  } else if ((faults & kFaultPredecessorLost) != 0) {
    mode = Mode::kDegraded;
  }

  // Longitudinal.
  const bool sensor_only = (faults & kFaultPredecessorLost) != 0;
  gap_reference_m_ =
      gap_.GapReference(target_gap, speed) * (sensor_only ? config_.sensor_only_gap_factor : 1.0);
  if (trailer_pending_) {
    gap_.OnGap(trailer_->gap_m, gap_reference_m_, Seconds(trailer_->stamp));
    trailer_pending_ = false;
  }
  double reference = 0.0;
  if (mode == Mode::kEmergencyStop) {
    profile_.Hold(0.0);
  } else if (config_.leader()) {
    reference = LeaderReference(dt_s, mode == Mode::kSafeStop);
  } else {
    const bool has_gap = (faults & kFaultTrailerLost) == 0;
    reference = has_gap ? FollowerReference(sensor_only) : 0.0;
    if (mode == Mode::kSafeStop) {
      // Down at the stop's rate, and never faster than the gap allows.
      reference =
          std::min(reference, std::max(reference_mps_ - config_.safe_stop_decel_mps2 * dt_s, 0.0));
    }
  }
  reference_mps_ = reference;

  // Lateral: lane keeping on a fresh estimate; otherwise ease the wheels straight.
  if ((faults & kFaultLaneLost) == 0) {
    const control::LaneKeepingOutput out =
        lane_keeping_.Update(lane_->preview_error_m, lane_->heading_error_rad, speed, dt_s);
    steer_rad_ = out.steer_rad;
    lateral_error_m_ = out.lateral_error_m;
  } else {
    lane_keeping_.Reset(steer_rad_);
    steer_rad_ = lane_keeping_.Update(0.0, 0.0, speed, dt_s).steer_rad;
  }

  // To the firmware.
  if (mode == Mode::kEmergencyStop) {
    if (!link_estopped_) {
      link_.EmergencyStop();
      link_estopped_ = true;
    }
  } else {
    if (link_estopped_) {
      link_.ClearEmergencyStop();
      link_estopped_ = false;
    }
    if (link_.state() == comms::LinkState::kConnected && !link_.arm_pending() && reference > 0.0 &&
        link_.telemetry() && link_.telemetry()->message.mode != cyclops_link_Mode_MODE_ARMED) {
      link_.Arm();
    }
  }
  link_.SetDriveSetpoint(static_cast<float>(reference), static_cast<float>(steer_rad_));

  // To the platoon.
  state_.sequence += 1;
  state_.stamp = now;
  state_.mode = mode;
  state_.faults = faults;
  state_.speed_mps = speed;
  state_.reference_mps = reference;
  state_.gap_m = trailer_ && !config_.leader() ? trailer_->gap_m : 0.0;
  state_.lateral_error_m = lateral_error_m_;
  state_.target_speed_mps = target_speed;
  state_.target_gap_m = target_gap;
  state_.stop_platoon = mode == Mode::kSafeStop || mode == Mode::kEmergencyStop;
}

}  // namespace cyclops::truck
