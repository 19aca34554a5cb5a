#include "cyclops/link/protocol.hpp"

namespace cyclops::link {

bool IsKnownMessageType(std::uint8_t type) {
  return type >= static_cast<std::uint8_t>(MessageType::kDriveCommand) &&
         type <= static_cast<std::uint8_t>(MessageType::kParamSave);
}

const char* ToString(MessageType type) {
  switch (type) {
    case MessageType::kDriveCommand:
      return "DriveCommand";
    case MessageType::kTelemetry:
      return "Telemetry";
    case MessageType::kHeartbeat:
      return "Heartbeat";
    case MessageType::kHello:
      return "Hello";
    case MessageType::kParamSet:
      return "ParamSet";
    case MessageType::kParamGet:
      return "ParamGet";
    case MessageType::kParamValue:
      return "ParamValue";
    case MessageType::kLog:
      return "Log";
    case MessageType::kParamSave:
      return "ParamSave";
  }
  return "unknown";
}

}  // namespace cyclops::link
