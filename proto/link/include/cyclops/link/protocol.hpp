#pragma once

#include <cstdint>

#include "link.pb.h"
#include "link_schema.hpp"

namespace cyclops::link {

// Bumped on any change of meaning that the schema hash cannot see (units, timing, semantics).
inline constexpr std::uint32_t kProtocolVersion = 1;

// The frame header's type byte. Values are part of the wire format: never reuse one.
enum class MessageType : std::uint8_t {
  kDriveCommand = 1,
  kTelemetry = 2,
  kHeartbeat = 3,
  kHello = 4,
  kParamSet = 5,
  kParamGet = 6,
  kParamValue = 7,
  kLog = 8,
  kParamSave = 9,
};

bool IsKnownMessageType(std::uint8_t type);
const char* ToString(MessageType type);

// The Hello a host sends to open session `session_id` (non-zero) with a firmware of this
// build's protocol and schema.
cyclops_link_Hello HostHello(std::uint32_t session_id);

template <class Message>
struct MessageTraits;

#define CYCLOPS_LINK_MESSAGE(Message, type_value)                          \
  template <>                                                              \
  struct MessageTraits<cyclops_link_##Message> {                           \
    static constexpr MessageType kType = MessageType::type_value;          \
    static constexpr std::size_t kMaxSize = cyclops_link_##Message##_size; \
  }

CYCLOPS_LINK_MESSAGE(DriveCommand, kDriveCommand);
CYCLOPS_LINK_MESSAGE(Telemetry, kTelemetry);
CYCLOPS_LINK_MESSAGE(Heartbeat, kHeartbeat);
CYCLOPS_LINK_MESSAGE(Hello, kHello);
CYCLOPS_LINK_MESSAGE(ParamSet, kParamSet);
CYCLOPS_LINK_MESSAGE(ParamGet, kParamGet);
CYCLOPS_LINK_MESSAGE(ParamValue, kParamValue);
CYCLOPS_LINK_MESSAGE(Log, kLog);
CYCLOPS_LINK_MESSAGE(ParamSave, kParamSave);

#undef CYCLOPS_LINK_MESSAGE

}  // namespace cyclops::link
