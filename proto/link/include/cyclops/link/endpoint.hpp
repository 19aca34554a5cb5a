#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include "cyclops/framing/frame_decoder.hpp"
#include "cyclops/framing/sequence.hpp"
#include "cyclops/link/codec.hpp"

namespace cyclops::link {

// One decoded link message of any type; `type` says which member is valid.
struct AnyMessage {
  MessageType type;
  std::uint16_t sequence;
  union {
    cyclops_link_DriveCommand drive_command;
    cyclops_link_Telemetry telemetry;
    cyclops_link_Heartbeat heartbeat;
    cyclops_link_Hello hello;
    cyclops_link_ParamSet param_set;
    cyclops_link_ParamGet param_get;
    cyclops_link_ParamValue param_value;
    cyclops_link_Log log;
    cyclops_link_ParamSave param_save;
  };
};

// The member of `message` holding a `Message`, or nullptr if it holds another type.
template <LinkMessage Message>
const Message* As(const AnyMessage& message) {
  if (message.type != MessageTraits<Message>::kType) {
    return nullptr;
  }
  if constexpr (std::is_same_v<Message, cyclops_link_DriveCommand>) {
    return &message.drive_command;
  } else if constexpr (std::is_same_v<Message, cyclops_link_Telemetry>) {
    return &message.telemetry;
  } else if constexpr (std::is_same_v<Message, cyclops_link_Heartbeat>) {
    return &message.heartbeat;
  } else if constexpr (std::is_same_v<Message, cyclops_link_Hello>) {
    return &message.hello;
  } else if constexpr (std::is_same_v<Message, cyclops_link_ParamSet>) {
    return &message.param_set;
  } else if constexpr (std::is_same_v<Message, cyclops_link_ParamGet>) {
    return &message.param_get;
  } else if constexpr (std::is_same_v<Message, cyclops_link_ParamValue>) {
    return &message.param_value;
  } else if constexpr (std::is_same_v<Message, cyclops_link_ParamSave>) {
    return &message.param_save;
  } else {
    static_assert(std::is_same_v<Message, cyclops_link_Log>);
    return &message.log;
  }
}

// The framing, decoding and accounting that both ends of the link share, with no I/O: bytes go in
// through Receive, frames come out of Encode, and the caller moves them. No heap; the firmware
// keeps one as a static object.
class Endpoint {
 public:
  Endpoint() = default;
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  // Feeds received bytes. Calls on_message(const AnyMessage&) for every frame that passes the
  // framing checks, has a known type and decodes; everything else is counted and dropped.
  template <class OnMessage>
  void Receive(std::span<const std::uint8_t> bytes, OnMessage&& on_message) {
    while (!bytes.empty()) {
      if (decoder_.Consume(bytes) == framing::FrameDecoder::Event::kFrame && DecodeFrame()) {
        on_message(static_cast<const AnyMessage&>(message_));
      }
    }
  }

  // Encodes `message` as the next frame of this direction. The span stays valid until the next
  // Encode; it is empty only if the message cannot be encoded (a programming error: sizes are
  // checked at compile time).
  template <LinkMessage Message>
  std::span<const std::uint8_t> Encode(const Message& message) {
    const std::size_t size = EncodeMessageFrame(message, tx_sequence_, tx_buffer_);
    if (size == 0) {
      return {};
    }
    ++tx_sequence_;
    return std::span<const std::uint8_t>(tx_buffer_.data(), size);
  }

  // As Encode, with a delimiter first: it ends whatever partial frame the peer holds, so a
  // frame sent after (re)connecting is not lost to earlier line noise.
  template <LinkMessage Message>
  std::span<const std::uint8_t> EncodeAfterDelimiter(const Message& message) {
    const std::size_t size =
        EncodeMessageFrame(message, tx_sequence_, std::span(tx_buffer_).subspan(1));
    if (size == 0) {
      return {};
    }
    ++tx_sequence_;
    tx_buffer_[0] = framing::kDelimiter;
    return std::span<const std::uint8_t>(tx_buffer_.data(), size + 1);
  }

  // A new session: the peer's sequence numbering starts over and any partial frame is dropped.
  void RestartSession();

  // The peer sent a well-formed message this end does not accept.
  void CountUnexpectedType() { ++unknown_types_; }
  void CountRejectedCommand() { ++commands_rejected_; }
  void CountTxOverflow() { ++tx_overflows_; }

  cyclops_link_LinkCounters counters() const;

 private:
  bool DecodeFrame();

  framing::FrameDecoder decoder_;
  framing::SequenceTracker rx_sequence_;
  std::uint16_t tx_sequence_ = 0;
  std::uint32_t unknown_types_ = 0;
  std::uint32_t decode_errors_ = 0;
  std::uint32_t commands_rejected_ = 0;
  std::uint32_t tx_overflows_ = 0;
  AnyMessage message_{};
  std::array<std::uint8_t, framing::kMaxEncodedFrameSize + 1> tx_buffer_{};
};

}  // namespace cyclops::link
