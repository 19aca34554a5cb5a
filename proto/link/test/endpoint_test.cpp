#include "cyclops/link/endpoint.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace cyclops::link {
namespace {

std::vector<std::uint8_t> Bytes(std::span<const std::uint8_t> s) {
  return {s.begin(), s.end()};
}

std::vector<AnyMessage> ReceiveAll(Endpoint& endpoint, const std::vector<std::uint8_t>& bytes) {
  std::vector<AnyMessage> got;
  endpoint.Receive(bytes, [&](const AnyMessage& m) { got.push_back(m); });
  return got;
}

TEST(Endpoint, DeliversDecodedMessagesWithTheirType) {
  Endpoint tx;
  Endpoint rx;
  cyclops_link_Heartbeat beat = cyclops_link_Heartbeat_init_zero;
  beat.uptime_ms = 42;
  beat.mode = cyclops_link_Mode_MODE_ARMED;
  std::vector<std::uint8_t> wire = Bytes(tx.Encode(beat));
  cyclops_link_Log log = cyclops_link_Log_init_zero;
  log.level = cyclops_link_LogLevel_LOG_LEVEL_WARNING;
  std::strcpy(log.text, "hello");
  const auto second = Bytes(tx.EncodeAfterDelimiter(log));
  wire.insert(wire.end(), second.begin(), second.end());

  const auto got = ReceiveAll(rx, wire);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].type, MessageType::kHeartbeat);
  EXPECT_EQ(got[0].heartbeat.uptime_ms, 42u);
  EXPECT_EQ(got[0].sequence, 0);
  EXPECT_EQ(got[1].type, MessageType::kLog);
  EXPECT_STREQ(got[1].log.text, "hello");
  EXPECT_EQ(got[1].sequence, 1);
  EXPECT_EQ(rx.counters().frames_ok, 2u);
  EXPECT_EQ(rx.counters().sequence_lost, 0u);
}

TEST(Endpoint, CountsUnknownTypesAndUndecodablePayloads) {
  Endpoint rx;
  std::vector<std::uint8_t> wire(framing::kMaxEncodedFrameSize);
  wire.resize(framing::EncodeFrame({framing::kWireVersion, 200, 0, 0}, {}, wire));
  std::vector<std::uint8_t> bad(framing::kMaxEncodedFrameSize);
  const std::vector<std::uint8_t> truncated_varint = {0x08, 0x80};
  bad.resize(framing::EncodeFrame({framing::kWireVersion, 1, 1, 0}, truncated_varint, bad));
  wire.insert(wire.end(), bad.begin(), bad.end());
  EXPECT_TRUE(ReceiveAll(rx, wire).empty());
  EXPECT_EQ(rx.counters().unknown_types, 1u);
  EXPECT_EQ(rx.counters().decode_errors, 1u);
  EXPECT_EQ(rx.counters().frames_ok, 2u);
}

TEST(Endpoint, CountsLostFramesFromTheSequence) {
  Endpoint tx;
  Endpoint rx;
  const cyclops_link_Heartbeat beat = cyclops_link_Heartbeat_init_zero;
  const auto first = Bytes(tx.Encode(beat));
  tx.Encode(beat);  // lost on the wire
  tx.Encode(beat);  // lost on the wire
  const auto fourth = Bytes(tx.Encode(beat));
  ReceiveAll(rx, first);
  ReceiveAll(rx, fourth);
  EXPECT_EQ(rx.counters().sequence_lost, 2u);
}

TEST(Endpoint, AHelloRestartsTheSendersNumbering) {
  Endpoint tx;
  Endpoint rx;
  const cyclops_link_Heartbeat beat = cyclops_link_Heartbeat_init_zero;
  for (int i = 0; i < 5; ++i) {
    ReceiveAll(rx, Bytes(tx.Encode(beat)));
  }
  Endpoint restarted_tx;
  const cyclops_link_Hello hello = cyclops_link_Hello_init_zero;
  ReceiveAll(rx, Bytes(restarted_tx.Encode(hello)));
  ReceiveAll(rx, Bytes(restarted_tx.Encode(beat)));
  EXPECT_EQ(rx.counters().sequence_stale, 0u);
  EXPECT_EQ(rx.counters().sequence_lost, 0u);
}

TEST(Endpoint, RestartSessionForgetsThePeersSequence) {
  Endpoint tx;
  Endpoint rx;
  const cyclops_link_Heartbeat beat = cyclops_link_Heartbeat_init_zero;
  ReceiveAll(rx, Bytes(tx.Encode(beat)));
  Endpoint restarted_tx;  // a peer that rebooted numbers from zero again
  rx.RestartSession();
  ReceiveAll(rx, Bytes(restarted_tx.Encode(beat)));
  EXPECT_EQ(rx.counters().sequence_duplicates, 0u);
  EXPECT_EQ(rx.counters().sequence_stale, 0u);
}

}  // namespace
}  // namespace cyclops::link
