#include "cyclops/common/frame_wire.hpp"

#include <gtest/gtest.h>

namespace cyclops {
namespace {

TEST(FrameWire, AHeaderRoundTrips) {
  const FrameHeader sent{640, 480, 1, 123456, 9'876'543'210ull};
  const auto bytes = EncodeFrameHeader(sent);
  EXPECT_EQ(bytes[0], 'C');
  EXPECT_EQ(bytes[3], 'R');
  const Result<FrameHeader> got = DecodeFrameHeader(bytes);
  ASSERT_TRUE(got.ok()) << got.status().message();
  EXPECT_EQ(got->width_px, 640u);
  EXPECT_EQ(got->height_px, 480u);
  EXPECT_EQ(got->channels, 1u);
  EXPECT_EQ(got->sequence, 123456u);
  EXPECT_EQ(got->capture_ns, 9'876'543'210ull);
  EXPECT_EQ(got->pixel_bytes(), 640u * 480u);
}

TEST(FrameWire, ABadHeaderIsRefusedWithItsReason) {
  auto bytes = EncodeFrameHeader({640, 480, 1, 0, 0});
  bytes[0] = 'X';
  Result<FrameHeader> got = DecodeFrameHeader(bytes);
  ASSERT_FALSE(got.ok());
  EXPECT_NE(got.status().message().find("magic"), std::string::npos);

  got = DecodeFrameHeader(EncodeFrameHeader({100000, 480, 1, 0, 0}));
  ASSERT_FALSE(got.ok());
  EXPECT_NE(got.status().message().find("100000x480"), std::string::npos);

  got = DecodeFrameHeader(EncodeFrameHeader({640, 480, 2, 0, 0}));
  ASSERT_FALSE(got.ok());
  EXPECT_NE(got.status().message().find("2 channels"), std::string::npos);
}

}  // namespace
}  // namespace cyclops
