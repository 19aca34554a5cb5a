#pragma once

// Consistent Overhead Byte Stuffing (Cheshire & Baker, 1999): the encoded block contains no 0x00,
// so 0x00 can delimit frames and a receiver resynchronises on the next delimiter after any error.
// These are the whole-buffer forms; FrameDecoder is the streaming decoder used on the wire.

#include <cstddef>
#include <cstdint>
#include <span>

namespace cyclops::framing {

// Bytes CobsEncode needs for `size` input bytes: one code byte per started 254-byte block.
constexpr std::size_t CobsMaxEncodedSize(std::size_t size) {
  return size + size / 254 + 1;
}

// Encodes `in` into `out` without a delimiter. Returns the encoded size, or 0 when `out` is
// smaller than CobsMaxEncodedSize(in.size()).
std::size_t CobsEncode(std::span<const std::uint8_t> in, std::span<std::uint8_t> out);

enum class CobsStatus : std::uint8_t {
  kOk,
  // A 0x00 inside the block, or a code byte pointing past the end.
  kMalformed,
  // The decoded block does not fit `out`.
  kOverflow,
};

struct CobsResult {
  CobsStatus status;
  std::size_t size;  // decoded bytes when status is kOk
};

// Decodes one encoded block (without its delimiter) into `out`.
CobsResult CobsDecode(std::span<const std::uint8_t> in, std::span<std::uint8_t> out);

}  // namespace cyclops::framing
