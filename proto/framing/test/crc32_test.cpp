#include "cyclops/framing/crc32.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string_view>

namespace cyclops::framing {
namespace {

std::span<const std::uint8_t> Bytes(std::string_view text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

TEST(Crc32, MatchesTheIsoHdlcCheckValue) {
  EXPECT_EQ(ComputeCrc32(Bytes("123456789")), 0xCBF43926u);
}

TEST(Crc32, OfNothingIsZero) {
  EXPECT_EQ(ComputeCrc32({}), 0u);
}

TEST(Crc32, IncrementalUpdatesEqualOneShot) {
  Crc32 crc;
  crc.Update(Bytes("1234"));
  crc.Update(Bytes("56789"));
  EXPECT_EQ(crc.value(), 0xCBF43926u);
}

TEST(Crc32, MatchesZlibOnKnownVectors) {
  // Values from zlib's crc32(): a common cross-check for CRC-32/ISO-HDLC.
  EXPECT_EQ(ComputeCrc32(Bytes("a")), 0xE8B7BE43u);
  EXPECT_EQ(ComputeCrc32(Bytes("The quick brown fox jumps over the lazy dog")), 0x414FA339u);
  const std::array<std::uint8_t, 4> zeros{};
  EXPECT_EQ(ComputeCrc32(zeros), 0x2144DF1Cu);
}

}  // namespace
}  // namespace cyclops::framing
