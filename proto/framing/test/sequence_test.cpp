#include "cyclops/framing/sequence.hpp"

#include <gtest/gtest.h>

namespace cyclops::framing {
namespace {

TEST(SequenceTracker, FirstThenNext) {
  SequenceTracker t;
  EXPECT_EQ(t.Observe(10), SequenceVerdict::kFirst);
  EXPECT_EQ(t.Observe(11), SequenceVerdict::kNext);
  EXPECT_EQ(t.lost(), 0u);
}

TEST(SequenceTracker, WrapsFrom0xFFFFToZero) {
  SequenceTracker t;
  t.Observe(0xFFFF);
  EXPECT_EQ(t.Observe(0), SequenceVerdict::kNext);
}

TEST(SequenceTracker, CountsLostFramesInAGap) {
  SequenceTracker t;
  t.Observe(0xFFFE);
  EXPECT_EQ(t.Observe(3), SequenceVerdict::kGap);  // FFFF, 0, 1, 2 missing
  EXPECT_EQ(t.lost(), 4u);
}

TEST(SequenceTracker, DuplicatesAndStaleFramesDoNotMoveTheLast) {
  SequenceTracker t;
  t.Observe(100);
  EXPECT_EQ(t.Observe(100), SequenceVerdict::kDuplicate);
  EXPECT_EQ(t.Observe(99), SequenceVerdict::kStale);
  EXPECT_EQ(t.Observe(101), SequenceVerdict::kNext);
  EXPECT_EQ(t.duplicates(), 1u);
  EXPECT_EQ(t.stale(), 1u);
}

TEST(SequenceTracker, HalfTheSpaceBackIsStale) {
  SequenceTracker t;
  t.Observe(0);
  EXPECT_EQ(t.Observe(0x8000), SequenceVerdict::kStale);
  EXPECT_EQ(t.Observe(0x7FFF), SequenceVerdict::kGap);
}

TEST(SequenceTracker, ResetStartsOver) {
  SequenceTracker t;
  t.Observe(500);
  t.Reset();
  EXPECT_EQ(t.Observe(3), SequenceVerdict::kFirst);
}

}  // namespace
}  // namespace cyclops::framing
