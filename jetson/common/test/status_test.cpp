#include "cyclops/common/status.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "cyclops/common/memory_stream.hpp"

namespace cyclops {
namespace {

Result<int> Parse(const std::string& s) {
  if (s.empty()) {
    return Status(StatusCode::kInvalidArgument, "empty");
  }
  return static_cast<int>(s.size());
}

TEST(Result, HoldsAValueOrAStatus) {
  const Result<int> good = Parse("abc");
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 3);
  EXPECT_TRUE(good.status().ok());
  const Result<int> bad = Parse("");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(bad.status().message(), "empty");
}

TEST(MemoryStream, ReadsWhatWasFedAndKeepsWhatWasWritten) {
  MemoryStream stream;
  const std::array<std::uint8_t, 3> in = {1, 2, 3};
  stream.Feed(in);
  std::array<std::uint8_t, 2> buffer{};
  EXPECT_EQ(*stream.Read(buffer, {}), 2u);
  EXPECT_EQ(*stream.Read(buffer, {}), 1u);
  EXPECT_EQ(*stream.Read(buffer, {}), 0u);
  EXPECT_TRUE(stream.Write(in).ok());
  EXPECT_EQ(stream.written.size(), 3u);
  stream.read_error = Status(StatusCode::kUnavailable, "unplugged");
  EXPECT_FALSE(stream.Read(buffer, {}).ok());
}

}  // namespace
}  // namespace cyclops
