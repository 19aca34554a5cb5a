#include "cyclops/control/supervisor/link_quality.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>

namespace cyclops::control {
namespace {

constexpr double kPeriodS = 1.0 / 30.0;
constexpr double kOutageS = 0.5;

// A sender at 30 Hz; each state is delivered or lost as the test says.
struct Link {
  LinkQuality quality{LinkQualityParams{}, kOutageS};
  std::uint32_t sequence = 1000;
  double t_s = 0.0;

  // The next state: sent, and delivered if `delivered`.
  void Send(bool delivered) {
    ++sequence;
    t_s += kPeriodS;
    if (delivered) {
      quality.OnSample(sequence, t_s);
    }
  }
  // `n` states, each lost with probability `loss` (mt19937's output is the same on every
  // platform, unlike the standard distributions).
  void SendRandom(int n, double loss, std::mt19937& rng) {
    const auto threshold = static_cast<std::uint32_t>(loss * 4294967296.0);
    for (int i = 0; i < n; ++i) {
      Send(rng() >= threshold);
    }
  }
  // `n` states, every `nth` lost.
  void SendPattern(int n, int nth) {
    for (int i = 0; i < n; ++i) {
      Send((sequence + 1) % static_cast<std::uint32_t>(nth) != 0);
    }
  }
};

TEST(LinkQuality, TwentyPercentRandomLossIsLossy) {
  Link link;
  std::mt19937 rng(7);
  link.SendRandom(90, 0.2, rng);  // 3 s: the window filled
  EXPECT_TRUE(link.quality.lossy());
  EXPECT_NEAR(link.quality.loss_fraction(), 0.2, 0.1);
  // And it stays lossy: the hysteresis holds the verdict through the rate's swings.
  for (int i = 0; i < 900; ++i) {
    link.SendRandom(1, 0.2, rng);
    ASSERT_TRUE(link.quality.lossy()) << "state " << i << " loss " << link.quality.loss_fraction();
  }
}

TEST(LinkQuality, OnePercentRandomLossIsNotLossy) {
  Link link;
  std::mt19937 rng(7);
  int lost = 0;
  for (int i = 0; i < 9000; ++i) {  // 5 minutes
    const std::uint32_t before = link.quality.missing();
    link.SendRandom(1, 0.01, rng);
    lost += link.quality.missing() > before ? 1 : 0;
    ASSERT_FALSE(link.quality.lossy()) << "state " << i;
  }
  EXPECT_GT(lost, 0);  // there was loss to see
}

TEST(LinkQuality, NoVerdictBeforeTheWindowHoldsEnough) {
  Link link;
  link.Send(true);
  for (int i = 0; i < 8; ++i) {
    link.Send(false);
    link.Send(true);
  }
  EXPECT_LT(link.quality.expected(), link.quality.params().min_samples);
  EXPECT_GT(link.quality.loss_fraction(), 0.4);
  EXPECT_FALSE(link.quality.lossy());
  link.SendPattern(30, 2);
  EXPECT_TRUE(link.quality.lossy());
}

TEST(LinkQuality, AnOutageIsNotLoss) {
  Link link;
  link.SendPattern(150, 1000);  // 5 s, clean
  for (int i = 0; i < 90; ++i) {
    link.Send(false);  // 3 s of silence: the freshness monitor's
  }
  link.Send(true);
  EXPECT_EQ(link.quality.missing(), 0u);
  EXPECT_EQ(link.quality.expected(), 1u);
  for (int i = 0; i < 150; ++i) {
    link.Send(true);
    ASSERT_FALSE(link.quality.lossy());
  }
}

TEST(LinkQuality, AnOutageEndsALossyVerdict) {
  Link link;
  std::mt19937 rng(3);
  link.SendRandom(150, 0.2, rng);
  ASSERT_TRUE(link.quality.lossy());
  for (int i = 0; i < 90; ++i) {
    link.Send(false);
  }
  // Back clean: not lossy from the first state on, though the window before the outage was.
  for (int i = 0; i < 60; ++i) {
    link.Send(true);
    ASSERT_FALSE(link.quality.lossy());
  }
}

TEST(LinkQuality, ASilenceShorterThanAnOutageIsLoss) {
  Link link;
  link.SendPattern(90, 1000);
  for (int i = 0; i < 12; ++i) {  // 0.4 s
    link.Send(false);
  }
  link.Send(true);
  EXPECT_EQ(link.quality.missing(), 12u);
  EXPECT_TRUE(link.quality.lossy());
}

TEST(LinkQuality, ASenderRestartStartsTheWindowAfresh) {
  Link link;
  std::mt19937 rng(5);
  link.SendRandom(150, 0.25, rng);
  ASSERT_TRUE(link.quality.lossy());
  // Restarted within a cycle, its numbering from the start.
  link.sequence = 0;
  link.Send(true);
  EXPECT_FALSE(link.quality.lossy());
  EXPECT_EQ(link.quality.expected(), 1u);
  EXPECT_EQ(link.quality.missing(), 0u);
  link.SendPattern(100, 1000);
  EXPECT_FALSE(link.quality.lossy());
  EXPECT_EQ(link.quality.missing(), 0u);
}

TEST(LinkQuality, AHugeJumpStartsTheWindowAfresh) {
  Link link;
  link.SendPattern(150, 4);
  ASSERT_TRUE(link.quality.lossy());
  link.sequence += 100000;
  link.Send(true);
  EXPECT_FALSE(link.quality.lossy());
  EXPECT_EQ(link.quality.expected(), 1u);
}

TEST(LinkQuality, DuplicatesAndReorderingAreNotLoss) {
  LinkQuality q(LinkQualityParams{}, kOutageS);
  double t_s = 0.0;
  // Pairs swapped by the network, each delivered twice, and an old state very late.
  for (std::uint32_t s = 2; s < 400; s += 2) {
    t_s += 2.0 * kPeriodS;
    q.OnSample(s + 1, t_s);
    q.OnSample(s, t_s);
    q.OnSample(s + 1, t_s);
    q.OnSample(s, t_s);
    if (s > 100) {
      q.OnSample(s - 50, t_s);
    }
    ASSERT_EQ(q.missing(), 0u) << s;
  }
  EXPECT_EQ(q.expected(), q.params().window_samples);
  EXPECT_FALSE(q.lossy());
}

TEST(LinkQuality, ALateStateFillsItsHole) {
  Link link;
  link.SendPattern(40, 1000);
  const std::uint32_t held = link.sequence + 1;
  link.Send(false);
  link.SendPattern(5, 1000);
  EXPECT_EQ(link.quality.missing(), 1u);
  link.quality.OnSample(held, link.t_s);
  EXPECT_EQ(link.quality.missing(), 0u);
}

TEST(LinkQuality, TheVerdictHasHysteresis) {
  Link link;
  link.SendPattern(150, 8);  // 12.5 %
  ASSERT_TRUE(link.quality.lossy());
  link.SendPattern(300, 14);  // about 7 %: between the thresholds, it stays lossy
  EXPECT_TRUE(link.quality.lossy());
  EXPECT_GT(link.quality.loss_fraction(), 0.05);
  // Clean again: it clears once fewer than 5 % of the window are missing (3 of 64), when the
  // older losses have slid out of it.
  int clean = 0;
  while (link.quality.lossy() && clean < 200) {
    link.Send(true);
    ++clean;
  }
  EXPECT_FALSE(link.quality.lossy());
  EXPECT_LT(link.quality.loss_fraction(), 0.05);
  EXPECT_LE(clean, 64);  // a window's worth at most

  // Starting at 7 %, a link never becomes lossy.
  Link fair;
  fair.SendPattern(600, 14);
  EXPECT_FALSE(fair.quality.lossy());
}

}  // namespace
}  // namespace cyclops::control
