#include "send_queue.hpp"

#include <gtest/gtest.h>

namespace cyclops::comms::viewer::foxglove {
namespace {

OutFrame Data(std::size_t bytes) {
  OutFrame frame = BinaryFrame(std::vector<std::uint8_t>(bytes, 0));
  frame.droppable = true;
  return frame;
}

TEST(SendQueue, DropsDataBeyondItsBytes) {
  SendQueue queue(100);
  EXPECT_EQ(queue.Push(Data(60)), PushResult::kQueued);
  EXPECT_EQ(queue.Push(Data(40)), PushResult::kQueued);
  EXPECT_EQ(queue.Push(Data(1)), PushResult::kDropped);
  EXPECT_EQ(queue.bytes(), 100u);
  EXPECT_EQ(queue.size(), 2u);
  queue.Pop();
  EXPECT_EQ(queue.bytes(), 40u);
  EXPECT_EQ(queue.Push(Data(60)), PushResult::kQueued);
  EXPECT_EQ(queue.Push(Data(101)), PushResult::kDropped);
}

TEST(SendQueue, KeepsControlMessagesToTwiceItsBytesThenOverflows) {
  SendQueue queue(100);
  EXPECT_EQ(queue.Push(Data(100)), PushResult::kQueued);
  EXPECT_EQ(queue.Push(TextFrame(std::string(100, 'x'))), PushResult::kQueued);
  EXPECT_EQ(queue.Push(TextFrame("y")), PushResult::kOverflow);
  queue.Clear();
  EXPECT_TRUE(queue.empty());
  EXPECT_EQ(queue.bytes(), 0u);
}

TEST(SendQueue, CountsTheMessageDataHeader) {
  SendQueue queue(1000);
  OutFrame frame = Data(10);
  frame.header_bytes = kMessageDataHeaderBytes;
  EXPECT_EQ(queue.Push(frame), PushResult::kQueued);
  EXPECT_EQ(queue.bytes(), 10u + kMessageDataHeaderBytes);
}

}  // namespace
}  // namespace cyclops::comms::viewer::foxglove
