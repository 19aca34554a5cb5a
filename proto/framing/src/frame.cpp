#include "cyclops/framing/frame.hpp"

#include <algorithm>
#include <array>
#include <cstring>

#include "cyclops/framing/crc32.hpp"

namespace cyclops::framing {
namespace {

std::uint32_t LoadLe32(std::span<const std::uint8_t, 4> bytes) {
  return static_cast<std::uint32_t>(bytes[0]) | static_cast<std::uint32_t>(bytes[1]) << 8 |
         static_cast<std::uint32_t>(bytes[2]) << 16 | static_cast<std::uint32_t>(bytes[3]) << 24;
}

}  // namespace

std::size_t EncodeFrame(const FrameHeader& header, std::span<const std::uint8_t> payload,
                        std::span<std::uint8_t> out) {
  if (payload.size() > kMaxPayloadSize) {
    return 0;
  }
  std::array<std::uint8_t, kMaxRawFrameSize> raw;  // NOLINT(cppcoreguidelines-pro-type-member-init)
  if (!payload.empty()) {
    std::memcpy(raw.data() + kHeaderSize, payload.data(), payload.size());
  }
  return EncodeFrameInPlace(header, raw, payload.size(), out);
}

std::size_t EncodeFrameInPlace(const FrameHeader& header,
                               std::span<std::uint8_t, kMaxRawFrameSize> raw,
                               std::size_t payload_size, std::span<std::uint8_t> out) {
  if (payload_size > kMaxPayloadSize || out.empty()) {
    return 0;
  }
  raw[0] = header.version;
  raw[1] = header.type;
  raw[2] = static_cast<std::uint8_t>(header.sequence & 0xFFu);
  raw[3] = static_cast<std::uint8_t>(header.sequence >> 8);
  raw[4] = header.flags;
  std::size_t size = kHeaderSize + payload_size;
  const std::uint32_t crc = ComputeCrc32(raw.first(size));
  for (int shift = 0; shift < 32; shift += 8) {
    raw[size++] = static_cast<std::uint8_t>(crc >> shift);
  }
  const std::size_t encoded = CobsEncode(raw.first(size), out.first(out.size() - 1));
  if (encoded == 0) {
    return 0;
  }
  out[encoded] = kDelimiter;
  return encoded + 1;
}

const char* ToString(FrameStatus status) {
  switch (status) {
    case FrameStatus::kOk:
      return "ok";
    case FrameStatus::kRunt:
      return "runt frame";
    case FrameStatus::kCrcMismatch:
      return "CRC mismatch";
    case FrameStatus::kUnknownVersion:
      return "unknown wire version";
    case FrameStatus::kReservedFlags:
      return "reserved flag set";
    case FrameStatus::kCobsError:
      return "COBS error";
    case FrameStatus::kOversize:
      return "oversize frame";
  }
  return "unknown";
}

ParsedFrame ParseRawFrame(std::span<const std::uint8_t> raw) {
  if (raw.size() < kMinRawFrameSize) {
    return {FrameStatus::kRunt, {}};
  }
  const std::size_t body = raw.size() - kCrcSize;
  if (ComputeCrc32(raw.first(body)) != LoadLe32(raw.subspan(body).first<4>())) {
    return {FrameStatus::kCrcMismatch, {}};
  }
  Frame frame{};
  frame.header.version = raw[0];
  frame.header.type = raw[1];
  frame.header.sequence = static_cast<std::uint16_t>(raw[2] | raw[3] << 8);
  frame.header.flags = raw[4];
  frame.payload = raw.subspan(kHeaderSize, body - kHeaderSize);
  if (frame.header.version != kWireVersion) {
    return {FrameStatus::kUnknownVersion, {}};
  }
  if ((frame.header.flags & kReservedFlagsMask) != 0) {
    return {FrameStatus::kReservedFlags, {}};
  }
  return {FrameStatus::kOk, frame};
}

ParsedFrame DecodeFrame(std::span<const std::uint8_t> encoded, std::span<std::uint8_t> scratch) {
  const CobsResult cobs =
      CobsDecode(encoded, scratch.first(std::min(scratch.size(), kMaxRawFrameSize)));
  switch (cobs.status) {
    case CobsStatus::kOk:
      return ParseRawFrame(scratch.first(cobs.size));
    case CobsStatus::kMalformed:
      return {FrameStatus::kCobsError, {}};
    case CobsStatus::kOverflow:
      return {FrameStatus::kOversize, {}};
  }
  return {FrameStatus::kCobsError, {}};
}

}  // namespace cyclops::framing
