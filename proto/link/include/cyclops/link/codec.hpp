#pragma once

// nanopb encode/decode of link messages into and out of frames, shared by the firmware and the
// Jetson. No heap: payloads are encoded into caller-provided buffers.

#include <pb_decode.h>
#include <pb_encode.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>

#include "cyclops/framing/frame.hpp"
#include "cyclops/link/protocol.hpp"

namespace cyclops::link {

template <class Message>
concept LinkMessage = requires {
  MessageTraits<Message>::kType;
};

// Every message fits one frame: checked here, for every type, at compile time.
static_assert(MessageTraits<cyclops_link_Telemetry>::kMaxSize <= framing::kMaxPayloadSize);
static_assert(MessageTraits<cyclops_link_Hello>::kMaxSize <= framing::kMaxPayloadSize);
static_assert(MessageTraits<cyclops_link_Log>::kMaxSize <= framing::kMaxPayloadSize);
static_assert(MessageTraits<cyclops_link_DriveCommand>::kMaxSize <= framing::kMaxPayloadSize);
static_assert(MessageTraits<cyclops_link_Heartbeat>::kMaxSize <= framing::kMaxPayloadSize);
static_assert(MessageTraits<cyclops_link_ParamSet>::kMaxSize <= framing::kMaxPayloadSize);
static_assert(MessageTraits<cyclops_link_ParamGet>::kMaxSize <= framing::kMaxPayloadSize);
static_assert(MessageTraits<cyclops_link_ParamValue>::kMaxSize <= framing::kMaxPayloadSize);
static_assert(MessageTraits<cyclops_link_ParamSave>::kMaxSize <= framing::kMaxPayloadSize);

// Encodes `message` as a payload. Returns its size (0 for an all-default proto3 message), or
// nothing if it does not fit `out` (never for an `out` of kMaxPayloadSize bytes).
template <LinkMessage Message>
std::optional<std::size_t> EncodePayload(const Message& message, std::span<std::uint8_t> out) {
  pb_ostream_t stream = pb_ostream_from_buffer(out.data(), out.size());
  if (!pb_encode(&stream, nanopb::MessageDescriptor<Message>::fields(), &message)) {
    return std::nullopt;
  }
  return stream.bytes_written;
}

// Decodes a payload into `message` (reset to defaults first). False on malformed input.
template <LinkMessage Message>
bool DecodePayload(std::span<const std::uint8_t> payload, Message& message) {
  // Every default in link.proto is zero, so zeroing the struct is the reset, and cheaper than
  // nanopb's field-by-field one.
  std::memset(&message, 0, sizeof message);
  pb_istream_t stream = pb_istream_from_buffer(payload.data(), payload.size());
  return pb_decode_ex(&stream, nanopb::MessageDescriptor<Message>::fields(), &message,
                      PB_DECODE_NOINIT);
}

// Encodes `message` into a complete frame (delimiter included). Returns its size, or 0 if `out`
// is smaller than framing::kMaxEncodedFrameSize needs for it.
template <LinkMessage Message>
std::size_t EncodeMessageFrame(const Message& message, std::uint16_t sequence,
                               std::span<std::uint8_t> out) {
  // The payload is encoded straight into the raw frame, between header and CRC.
  std::array<std::uint8_t, framing::kMaxRawFrameSize> raw;  // NOLINT: written before read
  const std::optional<std::size_t> size = EncodePayload(
      message, std::span(raw).subspan(framing::kHeaderSize, framing::kMaxPayloadSize));
  if (!size) {
    return 0;
  }
  const framing::FrameHeader header{
      framing::kWireVersion, static_cast<std::uint8_t>(MessageTraits<Message>::kType), sequence, 0};
  return framing::EncodeFrameInPlace(header, raw, *size, out);
}

}  // namespace cyclops::link
