#include "cyclops/sim/platoon_network.hpp"

#include <gtest/gtest.h>

namespace cyclops::sim {
namespace {

PlatoonState State(std::uint32_t id, std::uint32_t sequence) {
  PlatoonState s;
  s.truck_id = id;
  s.sequence = sequence;
  return s;
}

TEST(PlatoonNetwork, DeliversAfterTheDelayAndJitterInSendingOrder) {
  PlatoonNetwork net({0.010, 0.004, 0.0}, 3, 1);
  net.BroadcastState(0, State(0, 1), 0.0);
  EXPECT_TRUE(net.TakeDue(0.0099).empty());
  const auto due = net.TakeDue(0.0141);
  ASSERT_EQ(due.size(), 2u);  // to trucks 1 and 2, not back to 0
  EXPECT_EQ(due[0].to, 1u);
  EXPECT_EQ(due[1].to, 2u);
}

TEST(PlatoonNetwork, LosesTheConfiguredShareOfMessages) {
  PlatoonNetwork net({0.0, 0.0, 0.2}, 2, 7);
  for (std::uint32_t k = 0; k < 10000; ++k) {
    net.BroadcastState(0, State(0, k), 0.0);
  }
  const auto due = net.TakeDue(1.0);
  EXPECT_NEAR(static_cast<double>(due.size()) / 10000.0, 0.8, 0.015);
  EXPECT_EQ(net.counters().lost + net.counters().delivered, 10000u);
}

TEST(PlatoonNetwork, AnIsolatedTruckNeitherSendsNorHears) {
  PlatoonNetwork net({0.0, 0.0, 0.0}, 3, 1);
  net.SetIsolated(1, true);
  net.BroadcastState(1, State(1, 1), 0.0);
  net.BroadcastState(0, State(0, 1), 0.0);
  const auto due = net.TakeDue(1.0);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].to, 2u);
  EXPECT_EQ(net.counters().cut, 3u);  // 1 to 0, 1 to 2, 0 to 1
}

TEST(PlatoonNetwork, ExtraDelayHoldsOneTrucksTraffic) {
  PlatoonNetwork net({0.005, 0.0, 0.0}, 2, 1);
  net.SetExtraDelay(1, 0.5);
  net.SendCommand({}, 0.0);                 // to truck 0: on time
  net.BroadcastState(0, State(0, 1), 0.0);  // to truck 1: late
  EXPECT_EQ(net.TakeDue(0.01).size(), 1u);
  EXPECT_TRUE(net.TakeDue(0.4).empty());
  EXPECT_EQ(net.TakeDue(0.51).size(), 1u);
}

TEST(PlatoonNetwork, TheSameSeedLosesTheSameMessages) {
  const auto run = [](std::uint64_t seed) {
    PlatoonNetwork net({0.001, 0.003, 0.3}, 2, seed);
    std::vector<std::uint32_t> got;
    for (std::uint32_t k = 0; k < 200; ++k) {
      net.BroadcastState(0, State(0, k), k * 0.001);
      for (const auto& d : net.TakeDue(k * 0.001)) {
        got.push_back(std::get<PlatoonState>(d.message).sequence);
      }
    }
    return got;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

}  // namespace
}  // namespace cyclops::sim
