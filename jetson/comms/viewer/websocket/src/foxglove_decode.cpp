// The client's side of foxglove.websocket.v1 that the server acts on, decoded without
// exceptions: whatever a client sends, the answer is a message or an error saying why not.

#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "cyclops/comms/viewer/foxglove_protocol.hpp"

namespace cyclops::comms::viewer::foxglove {
namespace {

using nlohmann::json;

Status Invalid(std::string message) {
  return Status(StatusCode::kInvalidArgument, std::move(message));
}

// An id: a non-negative integer that fits 32 bits (1.0, -1 and "1" are not ids).
std::optional<std::uint32_t> U32(const json& value) {
  if (!value.is_number_integer()) {
    return std::nullopt;
  }
  if (value.is_number_unsigned()) {
    const auto n = value.get<std::uint64_t>();
    if (n > std::numeric_limits<std::uint32_t>::max()) {
      return std::nullopt;
    }
    return static_cast<std::uint32_t>(n);
  }
  const auto n = value.get<std::int64_t>();
  if (n < 0 || n > std::numeric_limits<std::uint32_t>::max()) {
    return std::nullopt;
  }
  return static_cast<std::uint32_t>(n);
}

Result<ClientMessage> DecodeSubscribe(const json& message) {
  const auto list = message.find("subscriptions");
  if (list == message.end() || !list->is_array()) {
    return Invalid("subscribe: \"subscriptions\" must be an array");
  }
  Subscribe subscribe;
  for (const json& entry : *list) {
    if (!entry.is_object() || !entry.contains("id") || !entry.contains("channelId")) {
      return Invalid("subscribe: each subscription needs \"id\" and \"channelId\"");
    }
    const auto id = U32(entry["id"]);
    const auto channel = U32(entry["channelId"]);
    if (!id || !channel) {
      return Invalid("subscribe: \"id\" and \"channelId\" must be unsigned 32-bit integers");
    }
    subscribe.subscriptions.push_back({*id, *channel});
  }
  return ClientMessage(std::move(subscribe));
}

Result<ClientMessage> DecodeUnsubscribe(const json& message) {
  const auto list = message.find("subscriptionIds");
  if (list == message.end() || !list->is_array()) {
    return Invalid("unsubscribe: \"subscriptionIds\" must be an array");
  }
  Unsubscribe unsubscribe;
  for (const json& entry : *list) {
    const auto id = U32(entry);
    if (!id) {
      return Invalid("unsubscribe: subscription ids must be unsigned 32-bit integers");
    }
    unsubscribe.subscription_ids.push_back(*id);
  }
  return ClientMessage(std::move(unsubscribe));
}

std::uint32_t GetU32(std::span<const std::uint8_t> bytes, std::size_t offset) {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    value |= static_cast<std::uint32_t>(bytes[offset + i]) << (8 * i);
  }
  return value;
}

}  // namespace

bool OffersSubprotocol(std::string_view header_value) {
  while (!header_value.empty()) {
    const std::size_t comma = header_value.find(',');
    std::string_view token = header_value.substr(0, comma);
    header_value =
        comma == std::string_view::npos ? std::string_view{} : header_value.substr(comma + 1);
    const std::size_t first = token.find_first_not_of(" \t");
    if (first == std::string_view::npos) {
      continue;
    }
    token = token.substr(first, token.find_last_not_of(" \t") - first + 1);
    if (token == kSubprotocol) {
      return true;
    }
  }
  return false;
}

Result<ClientMessage> DecodeClientText(std::string_view text) {
  const json message = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (message.is_discarded()) {
    return Invalid("the message is not valid JSON");
  }
  if (!message.is_object()) {
    return Invalid("the message is not a JSON object");
  }
  const auto op = message.find("op");
  if (op == message.end() || !op->is_string()) {
    return Invalid("the message has no \"op\" string");
  }
  const auto& name = op->get_ref<const std::string&>();
  if (name == "subscribe") {
    return DecodeSubscribe(message);
  }
  if (name == "unsubscribe") {
    return DecodeUnsubscribe(message);
  }
  return Invalid("op \"" + name + "\" is not supported by this server");
}

Result<ClientMessage> DecodeClientBinary(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) {
    return Invalid("an empty binary message");
  }
  if (bytes[0] != kClientOpServiceCallRequest) {
    return Invalid("binary opcode " + std::to_string(bytes[0]) +
                   " is not supported by this server");
  }
  constexpr std::size_t kFixed = 1 + 4 + 4 + 4;
  if (bytes.size() < kFixed) {
    return Invalid("service call request: " + std::to_string(bytes.size()) +
                   " bytes, shorter than its " + std::to_string(kFixed) + "-byte header");
  }
  ServiceCallRequest request;
  request.service_id = GetU32(bytes, 1);
  request.call_id = GetU32(bytes, 5);
  const std::uint32_t encoding_bytes = GetU32(bytes, 9);
  if (encoding_bytes > bytes.size() - kFixed) {
    return Invalid("service call request: its encoding's length (" +
                   std::to_string(encoding_bytes) + ") runs past the message's end");
  }
  const auto* begin = reinterpret_cast<const char*>(bytes.data());
  request.encoding.assign(begin + kFixed, encoding_bytes);
  request.data.assign(begin + kFixed + encoding_bytes, bytes.size() - kFixed - encoding_bytes);
  return ClientMessage(std::move(request));
}

}  // namespace cyclops::comms::viewer::foxglove
