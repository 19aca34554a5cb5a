#pragma once

#include <cstdint>

namespace cyclops::framing {

enum class SequenceVerdict : std::uint8_t {
  kFirst,      // first frame since Reset
  kNext,       // exactly one after the previous
  kGap,        // newer, with frames missing in between
  kDuplicate,  // same as the previous
  kStale,      // older than the previous (RFC 1982 serial-number comparison)
};

// Tracks one direction's 16-bit frame sequence for link statistics. Frames are not dropped on
// their header sequence; DriveCommand carries its own sequence for that.
class SequenceTracker {
 public:
  SequenceVerdict Observe(std::uint16_t sequence);
  void Reset() { have_last_ = false; }

  std::uint32_t lost() const { return lost_; }
  std::uint32_t duplicates() const { return duplicates_; }
  std::uint32_t stale() const { return stale_; }

 private:
  std::uint16_t last_ = 0;
  bool have_last_ = false;
  std::uint32_t lost_ = 0;
  std::uint32_t duplicates_ = 0;
  std::uint32_t stale_ = 0;
};

}  // namespace cyclops::framing
