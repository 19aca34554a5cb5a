#include "cyclops/framing/frame_decoder.hpp"

#include <algorithm>
#include <cstring>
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

FrameDecoder::Event FrameDecoder::Consume(std::span<const std::uint8_t>& bytes) {
  while (!bytes.empty()) {
    if (discarding_) {
      const void* delimiter = std::memchr(bytes.data(), kDelimiter, bytes.size());
      if (delimiter == nullptr) {
        bytes = {};
        return Event::kNone;
      }
      bytes = bytes.subspan(
          static_cast<std::size_t>(static_cast<const std::uint8_t*>(delimiter) - bytes.data()));
    } else if (block_remaining_ > 0) {
      // The rest of a COBS block is plain data up to its end, or up to a delimiter that cuts it.
      std::size_t run = std::min<std::size_t>(block_remaining_, bytes.size());
      if (const void* delimiter = std::memchr(bytes.data(), kDelimiter, run)) {
        run = static_cast<std::size_t>(static_cast<const std::uint8_t*>(delimiter) - bytes.data());
      }
      const std::size_t room = buffer_.size() - size_;
      if (run > room) {
        bytes = bytes.subspan(room + 1);  // the byte that does not fit is the one that fails
        return FailOversize();
      }
      std::memcpy(buffer_.data() + size_, bytes.data(), run);
      size_ += run;
      block_remaining_ = static_cast<std::uint8_t>(block_remaining_ - run);
      bytes = bytes.subspan(run);
      if (run > 0) {
        continue;
      }
    }
    if (bytes.empty()) {
      break;
    }
    const Event event = Push(bytes.front());
    bytes = bytes.subspan(1);
    if (event != Event::kNone) {
      return event;
    }
  }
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
