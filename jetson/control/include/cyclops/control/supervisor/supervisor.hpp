#pragma once

// The simplex supervisor (paper III-E, Fig. 2): lane keeping with gap control is the
// high-performance controller; following the preceding trailer's rear face on the lidar and
// slowing to a stop is the safety controller. Every cycle the monitors' verdicts come in and
// the supervisor decides the mode, which lateral controller steers, whether and how hard the
// truck stops, and whether it asks the whole platoon to stop.
//
// Priorities, highest first:
//   EMERGENCY_STOP  the centre's e-stop, the predecessor's e-stop, the leader's emergency
//                   braking, a follower moving without a gap measurement (lidar lost), or a
//                   truck moving blind (no lane, and no trailer to follow): it steers by the
//                   lane as it last saw it, which reaches 1.3 m ahead, so it stops as short as
//                   it can;
//   DEGRADED        camera lost (unhealthy, or no confident lane) on a follower that still
//                   tracks its predecessor's trailer: follow the trailer and slow to a stop;
//   SAFE_STOP       firmware link, centre (leader), leader's lidar, speed mismatch, another
//                   truck's stop request, a shutdown, or a lane lost at standstill;
//   DEGRADED        V2V from the predecessor lost: sensor-only gap control on a wider gap;
//                   or lossy (fresh, but many states missing) or late (fresh, but old on
//                   arrival): the same wider gap, with the feed-forward kept, since a link
//                   that drops or holds states may soon drop out; stale (older on arrival
//                   than a feed-forward is worth): the wider gap and sensor only;
//   NORMAL.
// A stop, once begun, is finished: the truck leaves it only at standstill with its cause
// gone, so a fault that flickers cannot make it lurch. A truck boots stopped, and a follower
// leaves the boot stop only once its predecessor's V2V is there.
//
// Each truck asks the platoon to stop for its own causes only (never for another's request),
// so a stop ends when the truck that asked is well again, and two trucks cannot hold each
// other stopped.

#include <cstdint>
#include <optional>

#include "cyclops/common/param_spec.hpp"
#include "cyclops/interfaces/modes.hpp"

namespace cyclops::control {

struct SupervisorParams {
  double standstill_mps = 0.05;
  double controlled_decel_mps2 = 0.5;   // SAFE_STOP and the camera-lost DEGRADED stop
  double sensor_only_gap_factor = 1.5;  // V2V lost or lossy
  // The speed-consistency monitor: measured against commanded speed, beyond this for this
  // long while the truck is driving (a blocked wheel, a slipping drive, a wrong encoder).
  double speed_mismatch_mps = 0.3;
  double speed_mismatch_fraction = 0.3;  // of the command, if that is larger
  double speed_mismatch_s = 2.0;
};

// Every key of the section `supervisor`, its unit and range (docs/params.md lists them).
const ParamTable<SupervisorParams>& SupervisorParamTable();

// The monitors' verdicts for one cycle. Freshness is judged by the caller against each
// input's age limit.
struct SupervisorInputs {
  bool leader = false;
  bool camera_healthy = true;
  bool lane_fresh = false;         // a fresh lane estimate of sufficient confidence
  bool lidar_fresh = false;        // scans arriving
  bool trailer_fresh = false;      // followers: the predecessor's trailer tracked
  bool predecessor_fresh = false;  // followers: its V2V state
  bool predecessor_lossy = false;  // followers: its V2V loses too many states (LinkQuality)
  bool predecessor_late = false;   // followers: its V2V arrives late (LinkLatency)
  bool predecessor_stale = false;  // ... too late to feed forward
  bool predecessor_emergency = false;
  bool platoon_stop_requested = false;  // another member asks the platoon to stop
  bool link_connected = false;
  bool center_fresh = false;  // leader
  bool center_emergency_stop = false;
  bool obstacle_brake = false;  // leader: emergency braking engaged
  bool shutdown = false;        // the program is stopping: stop for good
  double speed_mps = 0.0;       // measured
  double commanded_mps = 0.0;   // the reference last sent to the firmware
};

// Who steers: lane keeping on a fresh lane; a follower without one, its predecessor's
// trailer; a truck with neither, the lane as it last saw it (PathMemory), straight ahead
// once that runs out.
enum class LateralSource : std::uint8_t { kLaneKeeping, kTrailerFollow, kLastPath };
enum class StopKind : std::uint8_t { kNone, kControlled, kEmergency };

struct ModeTransition {
  double t_s = 0.0;
  Mode from = Mode::kSafeStop;
  Mode to = Mode::kSafeStop;
  std::uint32_t cause = kFaultNone;  // the faults behind the new mode
};

struct SupervisorDecision {
  Mode mode = Mode::kSafeStop;
  std::uint32_t faults = kFaultNone;  // every fault active now
  std::uint32_t cause = kFaultNone;   // the ones behind the mode
  LateralSource lateral = LateralSource::kLastPath;
  StopKind stop = StopKind::kControlled;
  double stop_decel_mps2 = 0.0;
  bool feed_forward = false;  // the predecessor's reference as feed-forward
  double gap_factor = 1.0;    // on the commanded gap
  bool request_platoon_stop = false;
  std::optional<ModeTransition> transition;  // set on the cycle the mode changed
};

class Supervisor {
 public:
  explicit Supervisor(SupervisorParams params = {}) : params_(params) {}

  SupervisorDecision Step(const SupervisorInputs& in, double t_s, double dt_s);

  Mode mode() const { return mode_; }
  const SupervisorParams& params() const { return params_; }

 private:
  std::uint32_t Faults(const SupervisorInputs& in, bool moving, double dt_s);

  SupervisorParams params_;
  Mode mode_ = Mode::kSafeStop;
  std::uint32_t emergency_latch_ = kFaultNone;
  // A truck boots stopped, waiting for its inputs.
  bool stopping_ = true;
  std::uint32_t stop_cause_ = kFaultNone;
  bool camera_latch_ = false;
  std::uint32_t camera_cause_ = kFaultNone;
  double mismatch_s_ = 0.0;
};

}  // namespace cyclops::control
