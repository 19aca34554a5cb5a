#pragma once

// The truck's operating modes and the faults that move it between them. Each truck publishes
// both on V2V, so that every member of the platoon knows why another one is not in NORMAL.

#include <cstdint>
#include <string>
#include <string_view>

namespace cyclops {

enum class Mode : std::uint8_t {
  kNormal,         // lane keeping and gap control (LV: speed profile)
  kDegraded,       // running on a fallback: lidar trailer-follow (camera lost, slowing to a
                   // stop) or gap control on a wider gap (V2V lost: sensor only; or
                   // V2V lossy or late)
  kSafeStop,       // controlled deceleration to standstill, lane keeping on
  kEmergencyStop,  // the hardest stop: the firmware holds neutral until cleared
};
const char* ToString(Mode mode);

// Bit set of reasons a truck is not in NORMAL.
enum Fault : std::uint32_t {
  kFaultNone = 0,
  kFaultLaneLost = 1u << 0,         // no fresh, confident lane estimate
  kFaultTrailerLost = 1u << 1,      // no fresh gap to the predecessor (followers)
  kFaultPredecessorLost = 1u << 2,  // no fresh V2V state from the predecessor
  kFaultFirmwareLink = 1u << 3,     // the OpenCR is not connected
  kFaultCenterLost = 1u << 4,       // the leader hears no control centre
  kFaultPlatoonStop = 1u << 5,      // another truck asked the platoon to stop
  kFaultEmergencyStop = 1u << 6,    // the centre's e-stop, or the predecessor's
  kFaultCameraUnhealthy = 1u << 7,  // camera health: frozen, black, saturated, no frames
  kFaultObstacle = 1u << 8,         // the leader's lidar sees an obstacle it must brake for
  kFaultLidarLost = 1u << 9,        // no scans from the lidar
  kFaultSpeedMismatch = 1u << 10,   // the measured speed does not follow the command
  kFaultShutdown = 1u << 11,        // the truck program is being stopped
  kFaultV2vLossy = 1u << 12,        // the predecessor's V2V arrives, but with too many losses
  kFaultV2vLate = 1u << 13,         // the predecessor's V2V arrives, but late (LinkLatency)
};
std::string FaultNames(std::uint32_t faults);

// How a truck's mode change reads in every log and viewer: "FV1 NORMAL -> SAFE_STOP
// (platoon_stop)"; from a mode to itself (its first state), "FV1 in NORMAL".
std::string ModeChangeText(std::string_view truck, Mode from, Mode to, std::uint32_t cause);

}  // namespace cyclops
