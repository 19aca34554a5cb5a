#pragma once

// A camera frame on a byte stream: how `cyclops-sim serve` hands each truck process the frames
// its simulated camera takes (the `sim:` camera source of cyclops-truck). A fixed header, then
// the pixels, row-major, `channels` bytes a pixel (1: grey, 3: BGR). Little-endian:
//   offset 0  magic "CYFR"
//          4  width_px   u32
//          8  height_px  u32
//         12  channels   u32
//         16  sequence   u32   counts frames from 0; a jump is frames the sender dropped
//         20  capture_ns u64   when the simulated camera exposed it, on the simulator's clock
// The reader stamps a frame on its own clock when it arrives: the processes share no clock.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "cyclops/common/status.hpp"

namespace cyclops {

struct FrameHeader {
  std::uint32_t width_px = 0;
  std::uint32_t height_px = 0;
  std::uint32_t channels = 1;
  std::uint32_t sequence = 0;
  std::uint64_t capture_ns = 0;

  std::size_t pixel_bytes() const {
    return static_cast<std::size_t>(width_px) * height_px * channels;
  }
};

inline constexpr std::size_t kFrameHeaderBytes = 28;
// Larger frames are refused: a corrupt header must not make the reader allocate gigabytes.
inline constexpr std::uint32_t kFrameMaxSidePx = 4096;

std::array<std::uint8_t, kFrameHeaderBytes> EncodeFrameHeader(const FrameHeader& header);
// Refuses a wrong magic, a zero or oversized side, and channels other than 1 or 3, saying which.
Result<FrameHeader> DecodeFrameHeader(std::span<const std::uint8_t, kFrameHeaderBytes> bytes);

}  // namespace cyclops
