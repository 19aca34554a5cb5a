#include "cyclops/framing/cobs.hpp"

#include <algorithm>
#include <cstring>

namespace cyclops::framing {

std::size_t CobsEncode(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) {
  if (out.size() < CobsMaxEncodedSize(in.size())) {
    return 0;
  }
  if (in.empty()) {
    out[0] = 1;
    return 1;
  }
  // Block by block: each block is a run of up to 254 non-zero bytes, copied whole, behind a
  // code byte that says where the next zero (or the end) is.
  std::size_t read = 0;
  std::size_t write = 0;
  for (;;) {
    const std::size_t limit = std::min<std::size_t>(254, in.size() - read);
    const auto* zero = static_cast<const std::uint8_t*>(std::memchr(in.data() + read, 0, limit));
    const std::size_t run =
        zero != nullptr ? static_cast<std::size_t>(zero - (in.data() + read)) : limit;
    out[write] = static_cast<std::uint8_t>(run + 1);
    std::memcpy(out.data() + write + 1, in.data() + read, run);
    write += run + 1;
    read += run;
    if (zero != nullptr) {
      ++read;  // the zero is implied by the code byte
      if (read == in.size()) {
        out[write++] = 1;  // input ends in a zero: one last, empty block
        return write;
      }
    } else if (read == in.size()) {
      return write;  // a full block carries no implied zero, so none follows at the end
    }
  }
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
