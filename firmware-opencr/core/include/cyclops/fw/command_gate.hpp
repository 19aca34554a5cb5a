#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "link.pb.h"

namespace cyclops::fw {

enum class CommandVerdict : std::uint8_t {
  kAccepted,
  kNotFinite,    // NaN or infinite speed or steering
  kStale,        // sequence not newer than the last accepted command
  kNotArmed,     // disarmed and the command does not ask to arm
  kEstopLatched  // e-stopped and the command does not clear it
};

const char* ToString(CommandVerdict verdict);

// Why the mode last changed, for the firmware's log.
enum class ModeCause : std::uint8_t {
  kBoot,
  kArmCommand,
  kResumed,
  kCommandTimeout,
  kDisarmTimeout,
  kEstopCommand,
  kEstopCleared,
  kNewSession,
};

const char* ToString(ModeCause cause);

// Decides what the drive outputs may do, from the DriveCommands that arrive and the time between
// them. The firmware's only path from the link to the throttle; it never acts on a stale command:
//  - DISARMED: neutral. A finite command with `arm` and a fresh sequence arms.
//  - ARMED: the command's speed (clamped to [0, V^max]) and steering are the targets.
//  - FAILSAFE: no valid command for the command timeout (the firmware cuts the throttle). The
//    speed target ramps to zero at the fail-safe deceleration; a fresh command before the
//    disarm timeout resumes, after it the gate disarms.
//  - ESTOP: latched by `estop` until a command with `clear_estop` (then DISARMED).
// Stopping cuts propulsion, never steering: the ESCs cannot brake, so a truck coasts about a
// metre from top speed, and with its wheels straight in a curve it would leave its lane. While
// the truck rolls, ESTOP keeps applying the steering of every fresh, finite command (the host
// steers it to a stop; the latch holds the throttle). Without a fresh command (FAILSAFE,
// DISARMED, or a host silent in ESTOP) the wheels follow the last accepted command's stop path
// by the encoder's distance since it came, the last angle holding past its end, or hold the
// last steering if it had none: one angle held from a curve into the straight after it (or
// from a straight into a curve) takes a coasting truck across the lane's edge. Only once the
// encoder says the truck stands do the wheels centre.
class CommandGate {
 public:
  struct Config {
    std::uint64_t command_timeout_us;
    std::uint64_t disarm_timeout_us;
    float failsafe_decel_mps2;
    float max_speed_mps;
  };

  explicit CommandGate(const Config& config) : config_(config) {}

  CommandVerdict OnCommand(const cyclops_link_DriveCommand& command, std::uint64_t now_us);
  // What the encoder says of the truck, each control period.
  struct Motion {
    bool rolling = false;  // faster than the standstill speed: a stop may not centre the wheels
    std::int32_t wheel_count = 0;
    float metres_per_count = 0.0f;
  };

  // Advances the timeouts, the fail-safe ramp and a stop's steering by one control period.
  void Update(std::uint64_t now_us, float dt_s, const Motion& motion);
  // The host started a new session (its Hello): disarm unless e-stopped, forget the sequence.
  void StartSession();
  void set_config(const Config& config) { config_ = config; }

  cyclops_link_Mode mode() const { return mode_; }
  ModeCause mode_cause() const { return mode_cause_; }
  // Bumped on every mode change, so callers can notice one.
  std::uint32_t mode_changes() const { return mode_changes_; }
  float speed_target_mps() const { return speed_target_mps_; }
  float steering_target_rad() const { return steering_target_rad_; }
  // True while the throttle may be above neutral.
  bool outputs_live() const {
    return mode_ == cyclops_link_Mode_MODE_ARMED || mode_ == cyclops_link_Mode_MODE_FAILSAFE;
  }
  std::uint32_t last_sequence() const { return last_sequence_; }
  std::uint64_t last_accepted_us() const { return last_accepted_us_; }
  bool timed_out_since_arm() const { return timed_out_since_arm_; }
  // Steering is held (or, in ESTOP, taken from the host) rather than centred: the outputs are
  // not live and the truck still rolls.
  bool steering_held() const { return mode_ != cyclops_link_Mode_MODE_ARMED && motion_.rolling; }

 private:
  void SetMode(cyclops_link_Mode mode, ModeCause cause);
  void Apply(const cyclops_link_DriveCommand& command, std::uint64_t now_us);
  // ESTOP: the host's steering, while the truck rolls.
  void SteerToStandstill(const cyclops_link_DriveCommand& command);
  // A fresh command's steering, and its stop path from where the wheel is now.
  void TakeSteering(const cyclops_link_DriveCommand& command);
  // Outside ARMED: the wheels of a truck that stands centre; a rolling one's follow the stop
  // path (or keep their angle).
  void SettleSteering();
  float StopPathAt(float distance_m) const;

  Config config_;
  cyclops_link_Mode mode_ = cyclops_link_Mode_MODE_DISARMED;
  ModeCause mode_cause_ = ModeCause::kBoot;
  std::uint32_t mode_changes_ = 0;
  bool have_sequence_ = false;
  std::uint32_t last_sequence_ = 0;
  std::uint64_t last_accepted_us_ = 0;
  bool timed_out_since_arm_ = false;
  Motion motion_;
  bool stop_finished_ = true;  // a truck boots standing
  // The last accepted command's steering and stop path, and the wheel count it came at.
  float commanded_steering_rad_ = 0.0f;
  std::array<float, sizeof(cyclops_link_DriveCommand::stop_path_rad) / sizeof(float)>
      stop_path_rad_{};
  std::size_t stop_path_count_ = 0;
  float stop_path_step_m_ = 0.0f;
  std::int32_t stop_path_origin_count_ = 0;
  float speed_target_mps_ = 0.0f;
  float steering_target_rad_ = 0.0f;
};

}  // namespace cyclops::fw
