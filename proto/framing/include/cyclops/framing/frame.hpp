#pragma once

// Link frame layout, before COBS (little-endian):
//
//   offset size field
//     0     1   wire version (kWireVersion); any other value is dropped and counted
//     1     1   message type
//     2     2   sequence: per direction, +1 for every frame sent, wraps at 2^16
//     4     1   flags: all bits reserved in wire version 1, must be 0
//     5     n   payload, n <= kMaxPayloadSize
//   5+n     4   CRC-32/ISO-HDLC over bytes 0 .. 4+n
//
// A raw frame is at most 249 bytes, so its COBS encoding is one block of at most 250 bytes, and
// with the 0x00 delimiter every frame fits a 256-byte buffer.

#include <cstddef>
#include <cstdint>
#include <span>

#include "cyclops/framing/cobs.hpp"

namespace cyclops::framing {

inline constexpr std::uint8_t kWireVersion = 1;
inline constexpr std::size_t kHeaderSize = 5;
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::size_t kMaxPayloadSize = 240;
inline constexpr std::size_t kMinRawFrameSize = kHeaderSize + kCrcSize;
inline constexpr std::size_t kMaxRawFrameSize = kHeaderSize + kMaxPayloadSize + kCrcSize;
inline constexpr std::size_t kMaxEncodedFrameSize = CobsMaxEncodedSize(kMaxRawFrameSize) + 1;
inline constexpr std::uint8_t kDelimiter = 0x00;
inline constexpr std::uint8_t kReservedFlagsMask = 0xFF;

static_assert(kMaxRawFrameSize <= 254, "a raw frame must fit one COBS block");
static_assert(kMaxEncodedFrameSize <= 256, "an encoded frame must fit a 256-byte buffer");

struct FrameHeader {
  std::uint8_t version = kWireVersion;
  std::uint8_t type = 0;
  std::uint16_t sequence = 0;
  std::uint8_t flags = 0;
};

struct Frame {
  FrameHeader header;
  std::span<const std::uint8_t> payload;
};

// Writes header, payload and CRC, COBS-encoded and followed by the delimiter, into `out`. Returns
// the bytes written, or 0 when the payload exceeds kMaxPayloadSize or `out` is too small (never
// for an `out` of kMaxEncodedFrameSize bytes).
std::size_t EncodeFrame(const FrameHeader& header, std::span<const std::uint8_t> payload,
                        std::span<std::uint8_t> out);

// As EncodeFrame, for a payload already written at raw[kHeaderSize ..] (saves copying it):
// `raw` is kMaxRawFrameSize bytes; the header and CRC are filled in around the payload.
std::size_t EncodeFrameInPlace(const FrameHeader& header,
                               std::span<std::uint8_t, kMaxRawFrameSize> raw,
                               std::size_t payload_size, std::span<std::uint8_t> out);

enum class FrameStatus : std::uint8_t {
  kOk,
  kRunt,  // shorter than header + CRC
  kCrcMismatch,
  kUnknownVersion,  // CRC good, wire version not ours
  kReservedFlags,   // CRC good, a reserved flag bit set
  kCobsError,       // malformed stuffing or a truncated block
  kOversize,        // longer than kMaxRawFrameSize before the delimiter
};

const char* ToString(FrameStatus status);

struct ParsedFrame {
  FrameStatus status = FrameStatus::kOk;
  Frame frame;  // valid when status is kOk; payload points into the parsed buffer
};

// Checks a de-stuffed frame (length, CRC, version, flags) and splits it into header and payload.
ParsedFrame ParseRawFrame(std::span<const std::uint8_t> raw);

// Decodes one encoded frame (without its delimiter) into `scratch` (at least kMaxRawFrameSize
// bytes) and checks it: the whole-buffer counterpart of FrameDecoder.
ParsedFrame DecodeFrame(std::span<const std::uint8_t> encoded, std::span<std::uint8_t> scratch);

}  // namespace cyclops::framing
