#include "cyclops/framing/frame_decoder.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

namespace cyclops::framing {
namespace {

std::vector<std::uint8_t> Encode(std::uint16_t sequence, const std::vector<std::uint8_t>& payload,
                                 std::uint8_t type = 1) {
  std::vector<std::uint8_t> out(kMaxEncodedFrameSize);
  out.resize(EncodeFrame({kWireVersion, type, sequence, 0}, payload, out));
  return out;
}

struct Seen {
  std::vector<std::uint16_t> sequences;
  std::vector<std::vector<std::uint8_t>> payloads;
  std::vector<FrameStatus> errors;
};

Seen Feed(FrameDecoder& decoder, const std::vector<std::uint8_t>& bytes) {
  Seen seen;
  for (const std::uint8_t b : bytes) {
    switch (decoder.Push(b)) {
      case FrameDecoder::Event::kFrame:
        seen.sequences.push_back(decoder.frame().header.sequence);
        seen.payloads.emplace_back(decoder.frame().payload.begin(), decoder.frame().payload.end());
        break;
      case FrameDecoder::Event::kError:
        seen.errors.push_back(decoder.last_error());
        break;
      case FrameDecoder::Event::kNone:
        break;
    }
  }
  return seen;
}

void Append(std::vector<std::uint8_t>& to, const std::vector<std::uint8_t>& bytes) {
  to.insert(to.end(), bytes.begin(), bytes.end());
}

TEST(FrameDecoder, DecodesBackToBackFrames) {
  FrameDecoder decoder;
  std::vector<std::uint8_t> stream;
  Append(stream, Encode(1, {0x00, 0x10}));
  Append(stream, Encode(2, {}));
  Append(stream, Encode(3, std::vector<std::uint8_t>(kMaxPayloadSize, 0x00)));
  const Seen seen = Feed(decoder, stream);
  EXPECT_EQ(seen.sequences, (std::vector<std::uint16_t>{1, 2, 3}));
  EXPECT_EQ(seen.payloads[0], (std::vector<std::uint8_t>{0x00, 0x10}));
  EXPECT_TRUE(seen.payloads[1].empty());
  EXPECT_EQ(seen.payloads[2].size(), kMaxPayloadSize);
  EXPECT_TRUE(seen.errors.empty());
  EXPECT_EQ(decoder.counters().frames_ok, 3u);
}

TEST(FrameDecoder, IgnoresDelimiterFloods) {
  FrameDecoder decoder;
  std::vector<std::uint8_t> stream(50, 0x00);
  Append(stream, Encode(9, {1}));
  stream.insert(stream.end(), 50, 0x00);
  const Seen seen = Feed(decoder, stream);
  EXPECT_EQ(seen.sequences, (std::vector<std::uint16_t>{9}));
  EXPECT_TRUE(seen.errors.empty());
  EXPECT_EQ(decoder.counters().errors(), 0u);
}

TEST(FrameDecoder, ResynchronisesAfterLeadingJunk) {
  FrameDecoder decoder;
  std::vector<std::uint8_t> stream = {0x13, 0x37, 0xFF, 0x42};
  Append(stream, Encode(5, {7}));  // junk runs into this frame: it is lost...
  Append(stream, Encode(6, {8}));  // ...and the decoder is back in step for the next
  const Seen seen = Feed(decoder, stream);
  EXPECT_EQ(seen.sequences, (std::vector<std::uint16_t>{6}));
  EXPECT_EQ(seen.errors.size(), 1u);
}

TEST(FrameDecoder, ALeadingDelimiterProtectsTheFirstFrameFromJunk) {
  FrameDecoder decoder;
  std::vector<std::uint8_t> stream = {0x13, 0x37, 0xFF, 0x42, 0x00};
  Append(stream, Encode(5, {7}));
  const Seen seen = Feed(decoder, stream);
  EXPECT_EQ(seen.sequences, (std::vector<std::uint16_t>{5}));
}

TEST(FrameDecoder, CountsATruncatedFrameAsACobsError) {
  FrameDecoder decoder;
  auto frame = Encode(5, {1, 2, 3, 4, 5, 6});
  std::vector<std::uint8_t> stream(frame.begin(), frame.begin() + 3);  // inside the first block
  stream.push_back(0x00);
  Append(stream, Encode(6, {1}));
  const Seen seen = Feed(decoder, stream);
  EXPECT_EQ(seen.errors, (std::vector<FrameStatus>{FrameStatus::kCobsError}));
  EXPECT_EQ(seen.sequences, (std::vector<std::uint16_t>{6}));
  EXPECT_EQ(decoder.counters().cobs_errors, 1u);
}

TEST(FrameDecoder, DropsAnOversizeRunAndRecoversAtTheNextDelimiter) {
  FrameDecoder decoder;
  std::vector<std::uint8_t> stream(1000, 0x01);  // decodes to an endless run of zeros
  stream.push_back(0x00);
  Append(stream, Encode(77, {1}));
  const Seen seen = Feed(decoder, stream);
  EXPECT_EQ(seen.errors, (std::vector<FrameStatus>{FrameStatus::kOversize}));
  EXPECT_EQ(seen.sequences, (std::vector<std::uint16_t>{77}));
  EXPECT_EQ(decoder.counters().oversize_frames, 1u);
}

TEST(FrameDecoder, HandlesFramesOfEveryBoundarySize) {
  // Raw frames of 249..255 bytes: the first fits, the others are oversize.
  for (std::size_t raw_size : {249u, 250u, 254u, 255u, 256u}) {
    std::vector<std::uint8_t> raw(raw_size, 0x5A);
    std::vector<std::uint8_t> stream(CobsMaxEncodedSize(raw.size()));
    stream.resize(CobsEncode(raw, stream));
    stream.push_back(0x00);
    FrameDecoder decoder;
    const Seen seen = Feed(decoder, stream);
    ASSERT_EQ(seen.errors.size(), 1u) << raw_size;
    EXPECT_EQ(seen.errors[0],
              raw_size <= kMaxRawFrameSize ? FrameStatus::kCrcMismatch : FrameStatus::kOversize)
        << raw_size;
  }
}

TEST(FrameDecoder, CountsEachKindOfErrorOnce) {
  FrameDecoder decoder;
  std::vector<std::uint8_t> stream;
  auto bad_crc = Encode(1, {1, 2, 3});
  bad_crc[2] ^= 0x40;
  Append(stream, bad_crc);
  Append(stream, {0x02, 0x11, 0x00});  // runt
  std::vector<std::uint8_t> unknown_version(kMaxEncodedFrameSize);
  unknown_version.resize(EncodeFrame({9, 1, 1, 0}, std::vector<std::uint8_t>{1}, unknown_version));
  Append(stream, unknown_version);
  std::vector<std::uint8_t> flags(kMaxEncodedFrameSize);
  flags.resize(EncodeFrame({kWireVersion, 1, 1, 0x02}, std::vector<std::uint8_t>{1}, flags));
  Append(stream, flags);
  Feed(decoder, stream);
  const FrameCounters& c = decoder.counters();
  EXPECT_EQ(c.crc_errors, 1u);
  EXPECT_EQ(c.runt_frames, 1u);
  EXPECT_EQ(c.unknown_versions, 1u);
  EXPECT_EQ(c.reserved_flags, 1u);
  EXPECT_EQ(c.frames_ok, 0u);
}

TEST(FrameDecoder, RecoversFromRandomNoiseOnTheNextValidFrame) {
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 300; ++trial) {
    FrameDecoder decoder;
    std::vector<std::uint8_t> noise(rng() % 700);
    for (auto& b : noise) {
      b = static_cast<std::uint8_t>(rng());
    }
    Feed(decoder, noise);
    std::vector<std::uint8_t> tail = {0x00};  // what a sender puts before its first frame
    Append(tail, Encode(1000, {0xAB, 0x00, 0xCD}));
    const Seen seen = Feed(decoder, tail);
    ASSERT_EQ(seen.sequences, (std::vector<std::uint16_t>{1000})) << "trial " << trial;
  }
}

TEST(FrameDecoder, ResetDropsAPartialFrame) {
  FrameDecoder decoder;
  const auto frame = Encode(3, {1, 2, 3});
  Feed(decoder, std::vector<std::uint8_t>(frame.begin(), frame.begin() + 3));
  decoder.Reset();
  const Seen seen = Feed(decoder, Encode(4, {1}));
  EXPECT_EQ(seen.sequences, (std::vector<std::uint16_t>{4}));
  EXPECT_TRUE(seen.errors.empty());
}

}  // namespace
}  // namespace cyclops::framing
