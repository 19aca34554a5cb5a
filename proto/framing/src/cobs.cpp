#include "cyclops/framing/cobs.hpp"

namespace cyclops::framing {

std::size_t CobsEncode(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) {
  if (out.size() < CobsMaxEncodedSize(in.size())) {
    return 0;
  }
  std::size_t code_index = 0;
  std::size_t write = 1;
  std::uint8_t code = 1;
  for (std::size_t read = 0; read < in.size(); ++read) {
    const std::uint8_t byte = in[read];
    if (byte == 0) {
      out[code_index] = code;
      code_index = write++;
      code = 1;
      continue;
    }
    out[write++] = byte;
    ++code;
    // A full block carries no implicit zero; start another only if input remains.
    if (code == 0xFF && read + 1 < in.size()) {
      out[code_index] = code;
      code_index = write++;
      code = 1;
    }
  }
  out[code_index] = code;
  return write;
}

CobsResult CobsDecode(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) {
  std::size_t read = 0;
  std::size_t write = 0;
  while (read < in.size()) {
    const std::uint8_t code = in[read++];
    if (code == 0) {
      return {CobsStatus::kMalformed, 0};
    }
    for (std::uint8_t i = 1; i < code; ++i) {
      if (read >= in.size() || in[read] == 0) {
        return {CobsStatus::kMalformed, 0};
      }
      if (write >= out.size()) {
        return {CobsStatus::kOverflow, 0};
      }
      out[write++] = in[read++];
    }
    if (code != 0xFF && read < in.size()) {
      if (write >= out.size()) {
        return {CobsStatus::kOverflow, 0};
      }
      out[write++] = 0;
    }
  }
  return {CobsStatus::kOk, write};
}

}  // namespace cyclops::framing
