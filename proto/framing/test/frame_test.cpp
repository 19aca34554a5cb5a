#include "cyclops/framing/frame.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace cyclops::framing {
namespace {

std::vector<std::uint8_t> Encode(const FrameHeader& header,
                                 const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> out(kMaxEncodedFrameSize);
  out.resize(EncodeFrame(header, payload, out));
  return out;
}

ParsedFrame DecodeWhole(const std::vector<std::uint8_t>& encoded_with_delimiter,
                        std::array<std::uint8_t, kMaxRawFrameSize>& scratch) {
  return DecodeFrame(std::span(encoded_with_delimiter).first(encoded_with_delimiter.size() - 1),
                     scratch);
}

TEST(Frame, RoundTripsHeaderAndPayload) {
  const FrameHeader header{kWireVersion, 7, 0xBEEF, 0};
  const std::vector<std::uint8_t> payload = {0x00, 0x01, 0x00, 0xFF, 0x7E};
  const auto encoded = Encode(header, payload);
  ASSERT_FALSE(encoded.empty());
  EXPECT_EQ(encoded.back(), kDelimiter);
  EXPECT_EQ(std::count(encoded.begin(), encoded.end(), 0), 1);

  std::array<std::uint8_t, kMaxRawFrameSize> scratch{};
  const ParsedFrame parsed = DecodeWhole(encoded, scratch);
  ASSERT_EQ(parsed.status, FrameStatus::kOk);
  EXPECT_EQ(parsed.frame.header.type, 7);
  EXPECT_EQ(parsed.frame.header.sequence, 0xBEEF);
  EXPECT_EQ(std::vector<std::uint8_t>(parsed.frame.payload.begin(), parsed.frame.payload.end()),
            payload);
}

TEST(Frame, EncodesTheDocumentedLayout) {
  // Empty payload: header 01 02 34 12 00, then CRC-32 of those five bytes, little-endian.
  const auto encoded = Encode({kWireVersion, 2, 0x1234, 0}, {});
  std::array<std::uint8_t, kMaxRawFrameSize> raw{};
  const CobsResult cobs = CobsDecode(std::span(encoded).first(encoded.size() - 1), raw);
  ASSERT_EQ(cobs.status, CobsStatus::kOk);
  ASSERT_EQ(cobs.size, kMinRawFrameSize);
  EXPECT_EQ(raw[0], 1);
  EXPECT_EQ(raw[1], 2);
  EXPECT_EQ(raw[2], 0x34);
  EXPECT_EQ(raw[3], 0x12);
  EXPECT_EQ(raw[4], 0);
  const std::uint32_t crc = raw[5] | std::uint32_t{raw[6]} << 8 | std::uint32_t{raw[7]} << 16 |
                            std::uint32_t{raw[8]} << 24;
  EXPECT_EQ(crc, 0x0ADD2BB9u);
}

TEST(Frame, TheLargestPayloadFitsTheBufferBound) {
  const std::vector<std::uint8_t> payload(kMaxPayloadSize, 0xA5);
  const auto encoded = Encode({kWireVersion, 1, 0, 0}, payload);
  EXPECT_EQ(encoded.size(), kMaxEncodedFrameSize);
  EXPECT_LE(encoded.size(), 256u);
}

TEST(Frame, RefusesAPayloadAboveTheLimit) {
  const std::vector<std::uint8_t> payload(kMaxPayloadSize + 1, 0xA5);
  std::vector<std::uint8_t> out(512);
  EXPECT_EQ(EncodeFrame({kWireVersion, 1, 0, 0}, payload, out), 0u);
}

TEST(Frame, RefusesAnOutputBufferThatIsTooSmall) {
  std::vector<std::uint8_t> out(kMinRawFrameSize + 1);  // no room for the delimiter
  EXPECT_EQ(EncodeFrame({kWireVersion, 1, 0, 0}, {}, out), 0u);
}

TEST(Frame, ParseRejectsRuntsBadCrcUnknownVersionsAndReservedFlags) {
  std::array<std::uint8_t, kMaxRawFrameSize> scratch{};
  EXPECT_EQ(ParseRawFrame(std::vector<std::uint8_t>(kMinRawFrameSize - 1, 1)).status,
            FrameStatus::kRunt);

  auto bad_crc = Encode({kWireVersion, 1, 5, 0}, {1, 2, 3});
  bad_crc[3] ^= 0x01;
  EXPECT_EQ(DecodeWhole(bad_crc, scratch).status, FrameStatus::kCrcMismatch);

  EXPECT_EQ(DecodeWhole(Encode({2, 1, 5, 0}, {1}), scratch).status, FrameStatus::kUnknownVersion);
  EXPECT_EQ(DecodeWhole(Encode({kWireVersion, 1, 5, 0x80}, {1}), scratch).status,
            FrameStatus::kReservedFlags);
}

TEST(Frame, EverySingleBitFlipIsDetected) {
  const auto encoded = Encode({kWireVersion, 1, 42, 0}, {0x08, 0x01, 0x15, 0x00, 0x00, 0x80, 0x3F});
  std::array<std::uint8_t, kMaxRawFrameSize> scratch{};
  for (std::size_t byte = 0; byte + 1 < encoded.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      auto corrupted = encoded;
      corrupted[byte] = static_cast<std::uint8_t>(corrupted[byte] ^ (1u << bit));
      // A flip to 0x00 splits the frame in two: check each piece.
      std::size_t start = 0;
      for (std::size_t i = 0; i < corrupted.size(); ++i) {
        if (corrupted[i] != 0) {
          continue;
        }
        const auto piece = std::span(corrupted).subspan(start, i - start);
        start = i + 1;
        if (piece.empty()) {
          continue;
        }
        EXPECT_NE(DecodeFrame(piece, scratch).status, FrameStatus::kOk)
            << "byte " << byte << " bit " << bit;
      }
    }
  }
}

}  // namespace
}  // namespace cyclops::framing
