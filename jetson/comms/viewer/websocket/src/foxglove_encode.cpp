// The server's side of foxglove.websocket.v1: its JSON and binary messages.

#include <nlohmann/json.hpp>

#include "cyclops/comms/viewer/foxglove_protocol.hpp"

namespace cyclops::comms::viewer::foxglove {
namespace {

using nlohmann::json;

// Topics and schemas come from our own code, but a stray byte in them must not throw out of
// the server's thread: invalid UTF-8 is replaced, not fatal.
std::string Dump(const json& message) {
  return message.dump(-1, ' ', false, json::error_handler_t::replace);
}

void PutU32(std::vector<std::uint8_t>& out, std::uint32_t value) {
  for (int shift = 0; shift < 32; shift += 8) {
    out.push_back(static_cast<std::uint8_t>(value >> shift));
  }
}

json Definition(std::string_view schema_name, std::string_view schema) {
  return {{"encoding", "json"},
          {"schemaName", schema_name},
          {"schemaEncoding", "jsonschema"},
          {"schema", schema}};
}

}  // namespace

std::string EncodeServerInfo(const ServerInfo& info) {
  return Dump({{"op", "serverInfo"},
               {"name", info.name},
               {"capabilities", info.capabilities},
               {"supportedEncodings", json::array({"json"})},
               {"metadata", json::object()},
               {"sessionId", info.session_id}});
}

std::string EncodeAdvertise(std::span<const AdvertisedChannel> channels) {
  json list = json::array();
  for (const AdvertisedChannel& channel : channels) {
    list.push_back({{"id", channel.id},
                    {"topic", channel.spec.topic},
                    {"encoding", channel.spec.message_encoding},
                    {"schemaName", channel.spec.schema_name},
                    {"schema", channel.spec.schema},
                    {"schemaEncoding", channel.spec.schema_encoding}});
  }
  return Dump({{"op", "advertise"}, {"channels", std::move(list)}});
}

std::string EncodeAdvertiseServices(std::span<const AdvertisedService> services) {
  json list = json::array();
  for (const AdvertisedService& service : services) {
    const ServiceSpec& spec = service.spec;
    list.push_back({{"id", service.id},
                    {"name", spec.name},
                    {"type", spec.type},
                    {"request", Definition(spec.request_schema_name, spec.request_schema)},
                    {"response", Definition(spec.response_schema_name, spec.response_schema)},
                    // The deprecated form, for viewers older than the request/response objects.
                    {"requestSchema", spec.request_schema},
                    {"responseSchema", spec.response_schema}});
  }
  return Dump({{"op", "advertiseServices"}, {"services", std::move(list)}});
}

std::string EncodeStatus(StatusLevel level, std::string_view message) {
  return Dump({{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}});
}

std::string EncodeServiceCallFailure(std::uint32_t service_id, std::uint32_t call_id,
                                     std::string_view message) {
  return Dump({{"op", "serviceCallFailure"},
               {"serviceId", service_id},
               {"callId", call_id},
               {"message", message}});
}

std::array<std::uint8_t, kMessageDataHeaderBytes> EncodeMessageDataHeader(
    std::uint32_t subscription_id, std::uint64_t timestamp_ns) {
  std::array<std::uint8_t, kMessageDataHeaderBytes> header{};
  header[0] = kOpMessageData;
  for (std::size_t i = 0; i < 4; ++i) {
    header[1 + i] = static_cast<std::uint8_t>(subscription_id >> (8 * i));
  }
  for (std::size_t i = 0; i < 8; ++i) {
    header[5 + i] = static_cast<std::uint8_t>(timestamp_ns >> (8 * i));
  }
  return header;
}

std::vector<std::uint8_t> EncodeServiceCallResponse(std::uint32_t service_id, std::uint32_t call_id,
                                                    std::string_view encoding,
                                                    std::span<const std::uint8_t> data) {
  std::vector<std::uint8_t> out;
  out.reserve(1 + 12 + encoding.size() + data.size());
  out.push_back(kOpServiceCallResponse);
  PutU32(out, service_id);
  PutU32(out, call_id);
  PutU32(out, static_cast<std::uint32_t>(encoding.size()));
  out.insert(out.end(), encoding.begin(), encoding.end());
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

}  // namespace cyclops::comms::viewer::foxglove
