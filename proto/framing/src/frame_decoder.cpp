#include "cyclops/framing/frame_decoder.hpp"

#include <span>

namespace cyclops::framing {

FrameDecoder::Event FrameDecoder::Push(std::uint8_t byte) {
  if (byte == kDelimiter) {
    if (discarding_) {
      Reset();
      return Event::kNone;  // the error was reported when it happened
    }
    if (!in_frame_) {
      return Event::kNone;
    }
    return Complete();
  }
  if (discarding_) {
    return Event::kNone;
  }
  in_frame_ = true;
  if (block_remaining_ == 0) {
    // A code byte: the previous block's implicit zero is real now that another block follows.
    if (zero_pending_ && !Append(0)) {
      return FailOversize();
    }
    block_remaining_ = static_cast<std::uint8_t>(byte - 1);
    zero_pending_ = byte != 0xFF;
    return Event::kNone;
  }
  if (!Append(byte)) {
    return FailOversize();
  }
  --block_remaining_;
  return Event::kNone;
}

void FrameDecoder::Reset() {
  size_ = 0;
  block_remaining_ = 0;
  in_frame_ = false;
  zero_pending_ = false;
  discarding_ = false;
}

bool FrameDecoder::Append(std::uint8_t byte) {
  if (size_ >= buffer_.size()) {
    return false;
  }
  buffer_[size_++] = byte;
  return true;
}

FrameDecoder::Event FrameDecoder::Complete() {
  const bool truncated = block_remaining_ != 0;
  const std::size_t size = size_;
  Reset();
  if (truncated) {
    last_error_ = FrameStatus::kCobsError;
    ++counters_.cobs_errors;
    return Event::kError;
  }
  const ParsedFrame parsed = ParseRawFrame(std::span(buffer_.data(), size));
  switch (parsed.status) {
    case FrameStatus::kOk:
      frame_ = parsed.frame;
      ++counters_.frames_ok;
      return Event::kFrame;
    case FrameStatus::kRunt:
      ++counters_.runt_frames;
      break;
    case FrameStatus::kCrcMismatch:
      ++counters_.crc_errors;
      break;
    case FrameStatus::kUnknownVersion:
      ++counters_.unknown_versions;
      break;
    case FrameStatus::kReservedFlags:
      ++counters_.reserved_flags;
      break;
    case FrameStatus::kCobsError:
    case FrameStatus::kOversize:
      break;  // not produced by ParseRawFrame
  }
  last_error_ = parsed.status;
  return Event::kError;
}

FrameDecoder::Event FrameDecoder::FailOversize() {
  Reset();
  discarding_ = true;
  last_error_ = FrameStatus::kOversize;
  ++counters_.oversize_frames;
  return Event::kError;
}

}  // namespace cyclops::framing
