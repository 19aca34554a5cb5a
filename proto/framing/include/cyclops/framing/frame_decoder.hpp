#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "cyclops/framing/counters.hpp"
#include "cyclops/framing/frame.hpp"

namespace cyclops::framing {

// Streaming frame decoder: one byte at a time, constant memory, no heap, so it can be fed from a
// UART interrupt or a DMA ring. After any error it discards input up to the next delimiter and
// starts over there; empty frames (delimiter floods) are ignored.
class FrameDecoder {
 public:
  enum class Event : std::uint8_t {
    kNone,   // byte consumed, no frame complete
    kFrame,  // frame() holds a valid frame until the next Push
    kError,  // a frame was dropped; last_error() says why
  };

  Event Push(std::uint8_t byte);

  // The same as Push over `bytes`, block by block rather than byte by byte: consumes bytes from
  // the front of `bytes` until a frame or an error completes (returned; `bytes` then holds the
  // rest) or the bytes run out (kNone).
  Event Consume(std::span<const std::uint8_t>& bytes);

  const Frame& frame() const { return frame_; }
  FrameStatus last_error() const { return last_error_; }
  const FrameCounters& counters() const { return counters_; }

  // Forgets any partial frame (after the link was reopened, say); counters are kept.
  void Reset();

 private:
  Event Complete();
  Event FailOversize();
  bool Append(std::uint8_t byte);

  std::array<std::uint8_t, kMaxRawFrameSize> buffer_{};
  std::size_t size_ = 0;
  std::uint8_t block_remaining_ = 0;  // data bytes left in the current COBS block
  bool in_frame_ = false;
  bool zero_pending_ = false;  // the current block ends in an implicit 0x00 unless it is the last
  bool discarding_ = false;
  Frame frame_{};
  FrameStatus last_error_ = FrameStatus::kOk;
  FrameCounters counters_{};
};

}  // namespace cyclops::framing
