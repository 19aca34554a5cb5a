#include "send_queue.hpp"

namespace cyclops::comms::viewer::foxglove {

OutFrame TextFrame(std::string_view text) {
  OutFrame frame;
  frame.body = std::make_shared<const std::vector<std::uint8_t>>(text.begin(), text.end());
  return frame;
}

OutFrame BinaryFrame(std::vector<std::uint8_t> bytes) {
  OutFrame frame;
  frame.binary = true;
  frame.body = std::make_shared<const std::vector<std::uint8_t>>(std::move(bytes));
  return frame;
}

PushResult SendQueue::Push(OutFrame frame) {
  const std::size_t limit = frame.droppable ? max_bytes_ : 2 * max_bytes_;
  const std::size_t size = frame.size();
  if (size > limit || bytes_ > limit - size) {
    return frame.droppable ? PushResult::kDropped : PushResult::kOverflow;
  }
  bytes_ += size;
  frames_.push_back(std::move(frame));
  return PushResult::kQueued;
}

void SendQueue::Pop() {
  bytes_ -= frames_.front().size();
  frames_.pop_front();
}

void SendQueue::Clear() {
  frames_.clear();
  bytes_ = 0;
}

}  // namespace cyclops::comms::viewer::foxglove
