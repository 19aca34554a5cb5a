#pragma once

// The messages of the Foxglove WebSocket protocol (foxglove.websocket.v1, as
// @foxglove/ws-protocol 0.8.0 speaks it) that the live server sends and understands, as bytes
// and text with no socket in sight, so that the wire format is tested on its own. Server
// messages are encoded; client messages are decoded into what the server acts on, or an error
// saying what was wrong with them.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "cyclops/common/status.hpp"
#include "cyclops/comms/viewer/viewer_sink.hpp"

namespace cyclops::comms::viewer {

// A service clients may call: request and response are JSON, described by JSON Schemas.
struct ServiceSpec {
  std::string name;  // e.g. "/center/set_speed"
  std::string type;  // e.g. "cyclops.SetSpeed"
  std::string request_schema_name;
  std::string request_schema;
  std::string response_schema_name;
  std::string response_schema;
};

namespace foxglove {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

// Whether a Sec-WebSocket-Protocol header's comma-separated list offers kSubprotocol.
bool OffersSubprotocol(std::string_view header_value);

enum class StatusLevel : std::uint8_t { kInfo = 0, kWarning = 1, kError = 2 };

struct ServerInfo {
  std::string name;
  std::vector<std::string> capabilities;
  std::string session_id;
};

struct AdvertisedChannel {
  ChannelId id = 0;
  ChannelSpec spec;
};

struct AdvertisedService {
  std::uint32_t id = 0;
  ServiceSpec spec;
};

// JSON text messages.
std::string EncodeServerInfo(const ServerInfo& info);
std::string EncodeAdvertise(std::span<const AdvertisedChannel> channels);
std::string EncodeAdvertiseServices(std::span<const AdvertisedService> services);
std::string EncodeStatus(StatusLevel level, std::string_view message);
std::string EncodeServiceCallFailure(std::uint32_t service_id, std::uint32_t call_id,
                                     std::string_view message);

// Binary messages: opcode, then little-endian fields. Message Data is the header below followed
// by the payload; the header is per subscription, the payload shared by every subscriber.
inline constexpr std::uint8_t kOpMessageData = 0x01;
inline constexpr std::uint8_t kOpServiceCallResponse = 0x03;
inline constexpr std::size_t kMessageDataHeaderBytes = 1 + 4 + 8;
std::array<std::uint8_t, kMessageDataHeaderBytes> EncodeMessageDataHeader(
    std::uint32_t subscription_id, std::uint64_t timestamp_ns);
std::vector<std::uint8_t> EncodeServiceCallResponse(std::uint32_t service_id, std::uint32_t call_id,
                                                    std::string_view encoding,
                                                    std::span<const std::uint8_t> data);

// Client messages the server acts on.
struct Subscription {
  std::uint32_t id = 0;
  std::uint32_t channel_id = 0;
};
struct Subscribe {
  std::vector<Subscription> subscriptions;
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
inline constexpr std::uint8_t kClientOpServiceCallRequest = 0x02;
struct ServiceCallRequest {
  std::uint32_t service_id = 0;
  std::uint32_t call_id = 0;
  std::string encoding;
  std::string data;
};
using ClientMessage = std::variant<Subscribe, Unsubscribe, ServiceCallRequest>;

// A text message: subscribe or unsubscribe. Anything else (bad JSON, a missing or mistyped
// field, an op this server does not offer) is an error naming what is wrong.
Result<ClientMessage> DecodeClientText(std::string_view text);
// A binary message: a service call request.
Result<ClientMessage> DecodeClientBinary(std::span<const std::uint8_t> bytes);

}  // namespace foxglove
}  // namespace cyclops::comms::viewer
