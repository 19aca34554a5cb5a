#include "cyclops/framing/cobs.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace cyclops::framing {
namespace {

using ::testing::ElementsAreArray;

std::vector<std::uint8_t> Encode(const std::vector<std::uint8_t>& in) {
  std::vector<std::uint8_t> out(CobsMaxEncodedSize(in.size()));
  out.resize(CobsEncode(in, out));
  return out;
}

std::vector<std::uint8_t> Range(int first, int last) {
  std::vector<std::uint8_t> v;
  for (int i = first; i <= last; ++i) {
    v.push_back(static_cast<std::uint8_t>(i));
  }
  return v;
}

struct Vector {
  std::vector<std::uint8_t> decoded;
  std::vector<std::uint8_t> encoded;
};

// The examples of Cheshire & Baker's paper as usually tabulated.
std::vector<Vector> PaperVectors() {
  std::vector<Vector> v = {
      {{}, {0x01}},
      {{0x00}, {0x01, 0x01}},
      {{0x00, 0x00}, {0x01, 0x01, 0x01}},
      {{0x00, 0x11, 0x00}, {0x01, 0x02, 0x11, 0x01}},
      {{0x11, 0x22, 0x00, 0x33}, {0x03, 0x11, 0x22, 0x02, 0x33}},
      {{0x11, 0x22, 0x33, 0x44}, {0x05, 0x11, 0x22, 0x33, 0x44}},
      {{0x11, 0x00, 0x00, 0x00}, {0x02, 0x11, 0x01, 0x01, 0x01}},
  };
  Vector full{Range(1, 254), {0xFF}};
  full.encoded.insert(full.encoded.end(), full.decoded.begin(), full.decoded.end());
  v.push_back(full);
  Vector with_zero{Range(0, 254), {0x01, 0xFF}};
  with_zero.encoded.insert(with_zero.encoded.end(), with_zero.decoded.begin() + 1,
                           with_zero.decoded.end());
  v.push_back(with_zero);
  Vector overflow{Range(1, 255), {0xFF}};
  const std::vector<std::uint8_t> first = Range(1, 254);
  overflow.encoded.insert(overflow.encoded.end(), first.begin(), first.end());
  overflow.encoded.push_back(0x02);
  overflow.encoded.push_back(0xFF);
  v.push_back(overflow);
  return v;
}

TEST(Cobs, EncodesThePaperVectors) {
  for (const Vector& v : PaperVectors()) {
    EXPECT_THAT(Encode(v.decoded), ElementsAreArray(v.encoded)) << "size " << v.decoded.size();
  }
}

TEST(Cobs, DecodesThePaperVectors) {
  for (const Vector& v : PaperVectors()) {
    std::vector<std::uint8_t> out(300);
    const CobsResult r = CobsDecode(v.encoded, out);
    ASSERT_EQ(r.status, CobsStatus::kOk);
    out.resize(r.size);
    EXPECT_THAT(out, ElementsAreArray(v.decoded));
  }
}

TEST(Cobs, EncodedBlocksNeverContainZero) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<std::uint8_t> in(rng() % 600);
    for (auto& b : in) {
      b = static_cast<std::uint8_t>(rng() % 3 == 0 ? 0 : rng());
    }
    const auto encoded = Encode(in);
    ASSERT_FALSE(encoded.empty());
    EXPECT_EQ(std::count(encoded.begin(), encoded.end(), 0), 0);
    EXPECT_LE(encoded.size(), CobsMaxEncodedSize(in.size()));
    std::vector<std::uint8_t> out(in.size() + 1);
    const CobsResult r = CobsDecode(encoded, out);
    ASSERT_EQ(r.status, CobsStatus::kOk);
    out.resize(r.size);
    EXPECT_EQ(out, in);
  }
}

TEST(Cobs, RefusesAnOutputBufferThatIsTooSmall) {
  std::vector<std::uint8_t> out(3);
  EXPECT_EQ(CobsEncode(std::vector<std::uint8_t>{1, 2, 3}, out), 0u);
}

TEST(Cobs, RejectsACodePointingPastTheEnd) {
  std::vector<std::uint8_t> out(16);
  EXPECT_EQ(CobsDecode(std::vector<std::uint8_t>{0x05, 0x11, 0x22}, out).status,
            CobsStatus::kMalformed);
}

TEST(Cobs, RejectsAZeroInsideTheBlock) {
  std::vector<std::uint8_t> out(16);
  EXPECT_EQ(CobsDecode(std::vector<std::uint8_t>{0x03, 0x11, 0x00}, out).status,
            CobsStatus::kMalformed);
  EXPECT_EQ(CobsDecode(std::vector<std::uint8_t>{0x00}, out).status, CobsStatus::kMalformed);
}

TEST(Cobs, ReportsOverflowInsteadOfWritingPastTheOutput) {
  std::vector<std::uint8_t> out(2);
  EXPECT_EQ(CobsDecode(std::vector<std::uint8_t>{0x04, 0x11, 0x22, 0x33}, out).status,
            CobsStatus::kOverflow);
  EXPECT_EQ(CobsDecode(std::vector<std::uint8_t>{0x03, 0x11, 0x22, 0x01}, out).status,
            CobsStatus::kOverflow);
}

}  // namespace
}  // namespace cyclops::framing
