#pragma once

#include <cstdint>

namespace cyclops::framing {

// What a receiver saw at the framing layer. Every non-empty delimited chunk increments exactly
// one of these.
struct FrameCounters {
  std::uint32_t frames_ok = 0;
  std::uint32_t crc_errors = 0;
  std::uint32_t cobs_errors = 0;
  std::uint32_t oversize_frames = 0;
  std::uint32_t runt_frames = 0;
  std::uint32_t unknown_versions = 0;
  std::uint32_t reserved_flags = 0;

  std::uint32_t errors() const {
    return crc_errors + cobs_errors + oversize_frames + runt_frames + unknown_versions +
           reserved_flags;
  }
};

}  // namespace cyclops::framing
