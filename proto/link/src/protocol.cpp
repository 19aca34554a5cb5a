#include "cyclops/link/protocol.hpp"

namespace cyclops::link {

cyclops_link_Hello HostHello(std::uint32_t session_id) {
  cyclops_link_Hello hello = cyclops_link_Hello_init_zero;
  hello.protocol_version = kProtocolVersion;
  hello.schema_hash = kSchemaHash;
  hello.role = cyclops_link_Role_ROLE_HOST;
  hello.session_id = session_id;
  return hello;
}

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
