#pragma once

// One client's outgoing messages, bounded in bytes, so that a client that reads slowly (or not
// at all) costs the server a fixed amount of memory and never holds up a writer.

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "cyclops/comms/viewer/foxglove_protocol.hpp"

namespace cyclops::comms::viewer::foxglove {

// A WebSocket message: a short header of its own (a Message Data's subscription id and time)
// and a body that may be shared by every client the same message goes to.
struct OutFrame {
  bool binary = false;
  // Channel data, which a slow client may lose; the rest (advertisements, statuses, service
  // answers) keeps the protocol's state and is not dropped.
  bool droppable = false;
  std::array<std::uint8_t, kMessageDataHeaderBytes> header{};
  std::size_t header_bytes = 0;
  std::shared_ptr<const std::vector<std::uint8_t>> body;

  std::size_t size() const { return header_bytes + (body ? body->size() : 0); }
};

OutFrame TextFrame(std::string_view text);
OutFrame BinaryFrame(std::vector<std::uint8_t> bytes);

enum class PushResult {
  kQueued,
  kDropped,   // droppable, and the queue was full: the frame is gone
  kOverflow,  // not droppable, and the queue is far beyond full: the client cannot keep up
};

// Not thread-safe: the session guards it.
class SendQueue {
 public:
  explicit SendQueue(std::size_t max_bytes) : max_bytes_(max_bytes) {}

  // Droppable frames are queued while the queue holds at most max_bytes with them; the others
  // up to twice that, since losing one would leave the client with a wrong picture.
  PushResult Push(OutFrame frame);

  bool empty() const { return frames_.empty(); }
  // The frame being written stays at the front (and counted) until Pop().
  const OutFrame& front() const { return frames_.front(); }
  void Pop();
  void Clear();
  std::size_t bytes() const { return bytes_; }
  std::size_t size() const { return frames_.size(); }

 private:
  std::size_t max_bytes_;
  std::size_t bytes_ = 0;
  std::deque<OutFrame> frames_;
};

}  // namespace cyclops::comms::viewer::foxglove
