#pragma once

// What the truck stack consumes and produces, in SI units and stamped with the time it was
// measured or sent: perception's lane and trailer estimates, V2V state from the predecessor,
// and the control centre's command. The platoon network (DDS) carries PlatoonState and
// CenterCommand; the simulator feeds them through its network model.

#include <cstdint>
#include <string>

#include "cyclops/common/clock.hpp"

namespace cyclops::truck {

enum class Mode : std::uint8_t {
  kNormal,         // lane keeping and gap control (LV: speed profile)
  kDegraded,       // a sensor lost, following on what is left (the supervisor's issue)
  kSafeStop,       // controlled deceleration to standstill
  kEmergencyStop,  // the e-stop: the firmware holds neutral until cleared
};
const char* ToString(Mode mode);

// Bit set of reasons a truck is not in NORMAL.
enum Fault : std::uint32_t {
  kFaultNone = 0,
  kFaultLaneLost = 1u << 0,         // no fresh lane estimate
  kFaultTrailerLost = 1u << 1,      // no fresh gap to the predecessor (followers)
  kFaultPredecessorLost = 1u << 2,  // no fresh V2V state from the predecessor
  kFaultFirmwareLink = 1u << 3,     // the OpenCR is not connected
  kFaultCenterLost = 1u << 4,       // the leader hears no control centre
  kFaultPlatoonStop = 1u << 5,      // another truck asked the platoon to stop
  kFaultEmergencyStop = 1u << 6,    // the centre's e-stop
};
std::string FaultNames(std::uint32_t faults);

struct LaneEstimate {
  double preview_error_m = 0.0;    // e_L: the truck's offset from the lane's centre path
  double heading_error_rad = 0.0;  // θ: the truck's heading relative to the path
  double curvature_per_m = 0.0;
  double confidence = 1.0;  // 0..1
  TimePoint stamp{};
};

struct TrailerEstimate {
  double gap_m = 0.0;      // lidar to the preceding trailer's rear face
  double lateral_m = 0.0;  // of the face centre, left positive
  double closing_mps = 0.0;
  double confidence = 1.0;
  TimePoint stamp{};
};

// What each truck publishes on V2V (paper: the saturated reference speed goes to the follower).
struct PlatoonState {
  std::uint32_t truck_id = 0;
  std::uint32_t sequence = 0;
  TimePoint stamp{};
  Mode mode = Mode::kNormal;
  std::uint32_t faults = kFaultNone;
  double speed_mps = 0.0;
  double reference_mps = 0.0;  // v̄_r,i
  double gap_m = 0.0;          // to the predecessor; 0 for the leader
  double lateral_error_m = 0.0;
  // The centre's targets relayed down the platoon (LV -> FV1 -> FV2, as in the paper).
  double target_speed_mps = 0.0;
  double target_gap_m = 0.0;
  bool stop_platoon = false;  // this truck, or one ahead, asks every truck behind to stop
};

struct CenterCommand {
  std::uint32_t sequence = 0;
  TimePoint stamp{};
  double target_speed_mps = 0.0;
  double target_gap_m = 1.2;
  bool emergency_stop = false;
  bool clear_emergency_stop = false;
};

}  // namespace cyclops::truck
