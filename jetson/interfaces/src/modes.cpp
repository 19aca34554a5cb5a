#include "cyclops/interfaces/modes.hpp"

#include <array>
#include <utility>

namespace cyclops {

const char* ToString(Mode mode) {
  switch (mode) {
    case Mode::kNormal:
      return "NORMAL";
    case Mode::kDegraded:
      return "DEGRADED";
    case Mode::kSafeStop:
      return "SAFE_STOP";
    case Mode::kEmergencyStop:
      return "EMERGENCY_STOP";
  }
  return "?";
}

std::string FaultNames(std::uint32_t faults) {
  static constexpr std::array<std::pair<std::uint32_t, const char*>, 14> kNames = {{
      {kFaultLaneLost, "lane_lost"},
      {kFaultTrailerLost, "trailer_lost"},
      {kFaultPredecessorLost, "predecessor_lost"},
      {kFaultFirmwareLink, "firmware_link"},
      {kFaultCenterLost, "center_lost"},
      {kFaultPlatoonStop, "platoon_stop"},
      {kFaultEmergencyStop, "emergency_stop"},
      {kFaultCameraUnhealthy, "camera_unhealthy"},
      {kFaultObstacle, "obstacle"},
      {kFaultLidarLost, "lidar_lost"},
      {kFaultSpeedMismatch, "speed_mismatch"},
      {kFaultShutdown, "shutdown"},
      {kFaultV2vLossy, "v2v_lossy"},
      {kFaultV2vLate, "v2v_late"},
  }};
  std::string out;
  for (const auto& [bit, name] : kNames) {
    if ((faults & bit) != 0) {
      out += out.empty() ? "" : "|";
      out += name;
    }
  }
  return out;
}

std::string ModeChangeText(std::string_view truck, Mode from, Mode to, std::uint32_t cause) {
  std::string text(truck);
  text += from == to ? std::string(" in ") + ToString(to)
                     : std::string(" ") + ToString(from) + " -> " + ToString(to);
  if (cause != kFaultNone) {
    text += " (" + FaultNames(cause) + ")";
  }
  return text;
}

}  // namespace cyclops
