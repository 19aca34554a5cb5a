#include "cyclops/framing/sequence.hpp"

namespace cyclops::framing {

SequenceVerdict SequenceTracker::Observe(std::uint16_t sequence) {
  if (!have_last_) {
    have_last_ = true;
    last_ = sequence;
    return SequenceVerdict::kFirst;
  }
  // RFC 1982: the difference taken modulo 2^16 and read as signed says newer or older.
  const auto delta = static_cast<std::int16_t>(static_cast<std::uint16_t>(sequence - last_));
  if (delta == 0) {
    ++duplicates_;
    return SequenceVerdict::kDuplicate;
  }
  if (delta < 0) {
    ++stale_;
    return SequenceVerdict::kStale;
  }
  last_ = sequence;
  if (delta == 1) {
    return SequenceVerdict::kNext;
  }
  lost_ += static_cast<std::uint32_t>(delta - 1);
  return SequenceVerdict::kGap;
}

}  // namespace cyclops::framing
