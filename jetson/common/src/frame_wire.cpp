#include "cyclops/common/frame_wire.hpp"

#include <string>

namespace cyclops {
namespace {

constexpr std::array<std::uint8_t, 4> kMagic = {'C', 'Y', 'F', 'R'};

template <typename T>
void Put(std::span<std::uint8_t> out, std::size_t at, T value) {
  for (std::size_t k = 0; k < sizeof(T); ++k) {
    out[at + k] = static_cast<std::uint8_t>(value >> (8 * k));
  }
}

template <typename T>
T Get(std::span<const std::uint8_t> in, std::size_t at) {
  T value = 0;
  for (std::size_t k = 0; k < sizeof(T); ++k) {
    value |= static_cast<T>(static_cast<T>(in[at + k]) << (8 * k));
  }
  return value;
}

}  // namespace

std::array<std::uint8_t, kFrameHeaderBytes> EncodeFrameHeader(const FrameHeader& header) {
  std::array<std::uint8_t, kFrameHeaderBytes> out{};
  for (std::size_t k = 0; k < kMagic.size(); ++k) {
    out[k] = kMagic[k];
  }
  Put(out, 4, header.width_px);
  Put(out, 8, header.height_px);
  Put(out, 12, header.channels);
  Put(out, 16, header.sequence);
  Put(out, 20, header.capture_ns);
  return out;
}

Result<FrameHeader> DecodeFrameHeader(std::span<const std::uint8_t, kFrameHeaderBytes> bytes) {
  for (std::size_t k = 0; k < kMagic.size(); ++k) {
    if (bytes[k] != kMagic[k]) {
      return Status(StatusCode::kDataLoss, "frame header: no CYFR magic");
    }
  }
  FrameHeader h;
  h.width_px = Get<std::uint32_t>(bytes, 4);
  h.height_px = Get<std::uint32_t>(bytes, 8);
  h.channels = Get<std::uint32_t>(bytes, 12);
  h.sequence = Get<std::uint32_t>(bytes, 16);
  h.capture_ns = Get<std::uint64_t>(bytes, 20);
  if (h.width_px == 0 || h.height_px == 0 || h.width_px > kFrameMaxSidePx ||
      h.height_px > kFrameMaxSidePx) {
    return Status(StatusCode::kDataLoss, "frame header: a frame of " + std::to_string(h.width_px) +
                                             "x" + std::to_string(h.height_px) + " pixels");
  }
  if (h.channels != 1 && h.channels != 3) {
    return Status(StatusCode::kDataLoss,
                  "frame header: " + std::to_string(h.channels) + " channels (1 or 3)");
  }
  return h;
}

}  // namespace cyclops
