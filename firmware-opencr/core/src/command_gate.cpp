#include "cyclops/fw/command_gate.hpp"

#include <algorithm>
#include <cmath>

namespace cyclops::fw {

const char* ToString(CommandVerdict verdict) {
  switch (verdict) {
    case CommandVerdict::kAccepted:
      return "accepted";
    case CommandVerdict::kNotFinite:
      return "not finite";
    case CommandVerdict::kStale:
      return "stale sequence";
    case CommandVerdict::kNotArmed:
      return "not armed";
    case CommandVerdict::kEstopLatched:
      return "e-stop latched";
  }
  return "unknown";
}

const char* ToString(ModeCause cause) {
  switch (cause) {
    case ModeCause::kBoot:
      return "boot";
    case ModeCause::kArmCommand:
      return "arm command";
    case ModeCause::kResumed:
      return "fresh command";
    case ModeCause::kCommandTimeout:
      return "command timeout";
    case ModeCause::kDisarmTimeout:
      return "disarm timeout";
    case ModeCause::kEstopCommand:
      return "e-stop command";
    case ModeCause::kEstopCleared:
      return "e-stop cleared";
    case ModeCause::kNewSession:
      return "new host session";
  }
  return "unknown";
}

CommandVerdict CommandGate::OnCommand(const cyclops_link_DriveCommand& command,
                                      std::uint64_t now_us) {
  if (!std::isfinite(command.speed_ref_mps) || !std::isfinite(command.steering_rad)) {
    return CommandVerdict::kNotFinite;
  }
  // Serial-number comparison, so a session may run through the 32-bit wrap.
  if (have_sequence_ && static_cast<std::int32_t>(command.sequence - last_sequence_) <= 0) {
    return CommandVerdict::kStale;
  }
  have_sequence_ = true;
  last_sequence_ = command.sequence;

  if (command.estop) {
    if (mode_ != cyclops_link_Mode_MODE_ESTOP) {
      SetMode(cyclops_link_Mode_MODE_ESTOP, ModeCause::kEstopCommand);
    }
    speed_target_mps_ = 0.0f;
    SteerToStandstill(command);
    return CommandVerdict::kAccepted;
  }
  switch (mode_) {
    case cyclops_link_Mode_MODE_ESTOP:
      if (!command.clear_estop) {
        SteerToStandstill(command);  // the throttle stays latched
        return CommandVerdict::kEstopLatched;
      }
      SetMode(cyclops_link_Mode_MODE_DISARMED, ModeCause::kEstopCleared);
      SettleSteering();
      return CommandVerdict::kAccepted;
    case cyclops_link_Mode_MODE_BOOT:
    case cyclops_link_Mode_MODE_DISARMED:
      if (!command.arm) {
        return CommandVerdict::kNotArmed;
      }
      SetMode(cyclops_link_Mode_MODE_ARMED, ModeCause::kArmCommand);
      timed_out_since_arm_ = false;
      break;
    case cyclops_link_Mode_MODE_FAILSAFE:
      SetMode(cyclops_link_Mode_MODE_ARMED, ModeCause::kResumed);
      break;
    case cyclops_link_Mode_MODE_ARMED:
      break;
  }
  Apply(command, now_us);
  return CommandVerdict::kAccepted;
}

void CommandGate::Apply(const cyclops_link_DriveCommand& command, std::uint64_t now_us) {
  last_accepted_us_ = now_us;
  speed_target_mps_ = std::clamp(command.speed_ref_mps, 0.0f, config_.max_speed_mps);
  TakeSteering(command);
  steering_target_rad_ = commanded_steering_rad_;
  stop_finished_ = false;  // driving: the next stop steers until the truck stands
}

void CommandGate::TakeSteering(const cyclops_link_DriveCommand& command) {
  if (command.keep_steering) {
    return;  // the angle and the path in force, from where they began
  }
  commanded_steering_rad_ = command.steering_rad;
  // A path needs a positive step and finite angles; anything else is no path (hold).
  bool valid = command.stop_path_step_m > 0.0f && std::isfinite(command.stop_path_step_m);
  for (pb_size_t k = 0; k < command.stop_path_rad_count && valid; ++k) {
    valid = std::isfinite(command.stop_path_rad[k]);
  }
  stop_path_count_ = valid ? command.stop_path_rad_count : 0;
  for (std::size_t k = 0; k < stop_path_count_; ++k) {
    stop_path_rad_[k] = command.stop_path_rad[k];
  }
  stop_path_step_m_ = command.stop_path_step_m;
  stop_path_origin_count_ = motion_.wheel_count;
}

void CommandGate::SteerToStandstill(const cyclops_link_DriveCommand& command) {
  TakeSteering(command);
  SettleSteering();
}

float CommandGate::StopPathAt(float distance_m) const {
  if (stop_path_count_ == 0) {
    return commanded_steering_rad_;
  }
  // Point 0 is the command's own steering, point k its path's element k - 1.
  const float u = std::max(0.0f, distance_m / stop_path_step_m_);
  const auto k = static_cast<std::size_t>(u);
  if (k >= stop_path_count_) {
    return stop_path_rad_[stop_path_count_ - 1];
  }
  const float from = k == 0 ? commanded_steering_rad_ : stop_path_rad_[k - 1];
  return from + (u - static_cast<float>(k)) * (stop_path_rad_[k] - from);
}

void CommandGate::SettleSteering() {
  if (mode_ == cyclops_link_Mode_MODE_ARMED) {
    stop_finished_ = false;
    return;
  }
  // A stop ends at standstill: the wheels centre, and a truck rolled afterwards (pushed, or
  // on a slope) is no stop to steer.
  if (!motion_.rolling || stop_finished_) {
    stop_finished_ = true;
    steering_target_rad_ = 0.0f;
    return;
  }
  // Signed difference, so the path survives the count's wrap.
  const auto counts =
      static_cast<std::int32_t>(static_cast<std::uint32_t>(motion_.wheel_count) -
                                static_cast<std::uint32_t>(stop_path_origin_count_));
  steering_target_rad_ = StopPathAt(static_cast<float>(counts) * motion_.metres_per_count);
}

void CommandGate::Update(std::uint64_t now_us, float dt_s, const Motion& motion) {
  motion_ = motion;
  const std::uint64_t silent_us = now_us > last_accepted_us_ ? now_us - last_accepted_us_ : 0;
  if (mode_ == cyclops_link_Mode_MODE_ARMED && silent_us >= config_.command_timeout_us) {
    SetMode(cyclops_link_Mode_MODE_FAILSAFE, ModeCause::kCommandTimeout);
    timed_out_since_arm_ = true;
  }
  if (mode_ == cyclops_link_Mode_MODE_FAILSAFE) {
    if (silent_us >= config_.disarm_timeout_us) {
      SetMode(cyclops_link_Mode_MODE_DISARMED, ModeCause::kDisarmTimeout);
    } else {
      speed_target_mps_ = std::max(0.0f, speed_target_mps_ - config_.failsafe_decel_mps2 * dt_s);
    }
  }
  if (!outputs_live()) {
    speed_target_mps_ = 0.0f;
  }
  SettleSteering();
}

void CommandGate::StartSession() {
  have_sequence_ = false;
  if (mode_ != cyclops_link_Mode_MODE_ESTOP && mode_ != cyclops_link_Mode_MODE_DISARMED) {
    SetMode(cyclops_link_Mode_MODE_DISARMED, ModeCause::kNewSession);
  }
  if (mode_ != cyclops_link_Mode_MODE_ESTOP) {
    speed_target_mps_ = 0.0f;
  }
  SettleSteering();
}

void CommandGate::SetMode(cyclops_link_Mode mode, ModeCause cause) {
  mode_ = mode;
  mode_cause_ = cause;
  ++mode_changes_;
}

}  // namespace cyclops::fw
