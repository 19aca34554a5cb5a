#include "cyclops/fw/param_image.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>

#include "cyclops/framing/crc32.hpp"

namespace cyclops::fw {
namespace {

std::array<std::uint8_t, kParamImageMaxSize> Image(const Params& p, std::size_t* size = nullptr) {
  std::array<std::uint8_t, kParamImageMaxSize> image{};
  image.fill(0xFF);
  const std::size_t n = SerializeParams(p, image);
  EXPECT_GT(n, 0u);
  if (size != nullptr) {
    *size = n;
  }
  return image;
}

TEST(ParamImage, RoundTrips) {
  Params stored = Params::ForTruck(2);
  stored.speed_kp = 1.1f;
  stored.servo_center_us = 1530.0f;
  const auto image = Image(stored);
  Params loaded;
  ASSERT_EQ(LoadParams(image, loaded), ParamLoad::kLoaded);
  EXPECT_EQ(std::memcmp(&loaded, &stored, sizeof loaded), 0);
}

TEST(ParamImage, ErasedFlashIsEmpty) {
  std::array<std::uint8_t, kParamImageMaxSize> erased{};
  erased.fill(0xFF);
  Params p;
  EXPECT_EQ(LoadParams(erased, p), ParamLoad::kEmpty);
}

TEST(ParamImage, AnyCorruptionFallsBackToDefaults) {
  Params stored;
  stored.speed_kp = 1.1f;
  std::size_t size = 0;
  const auto image = Image(stored, &size);
  for (std::size_t byte = 0; byte < size; ++byte) {
    auto bad = image;
    bad[byte] ^= 0x04;
    Params p;
    const ParamLoad load = LoadParams(bad, p);
    EXPECT_TRUE(load == ParamLoad::kCorrupt || load == ParamLoad::kEmpty) << byte;
    EXPECT_FLOAT_EQ(p.speed_kp, Params{}.speed_kp);
  }
}

TEST(ParamImage, RefusesOutOfRangeOrInconsistentValuesEvenWithAGoodCrc) {
  Params stored;
  stored.speed_kp = 1000.0f;  // out of range, written by a buggy or foreign build
  Params p;
  EXPECT_EQ(LoadParams(Image(stored), p), ParamLoad::kInvalid);
  EXPECT_FLOAT_EQ(p.speed_kp, 0.8f);
  Params inconsistent;
  inconsistent.servo_min_us = 1500.0f;  // above the centre
  EXPECT_EQ(LoadParams(Image(inconsistent), p), ParamLoad::kInvalid);
}

TEST(ParamImage, AStoredSetWhoseChangesOnlyAgreeTogetherLoads) {
  // Applied one by one, each of these would be inconsistent with the defaults.
  Params stored;
  stored.servo_center_us = 1700.0f;
  stored.servo_min_us = 1600.0f;
  stored.servo_max_us = 2000.0f;
  Params p;
  ASSERT_EQ(LoadParams(Image(stored), p), ParamLoad::kLoaded);
  EXPECT_FLOAT_EQ(p.servo_min_us, 1600.0f);
}

TEST(ParamImage, SkipsIdsThisBuildDoesNotKnow) {
  Params stored;
  stored.speed_ki_per_s = 3.0f;
  std::size_t size = 0;
  auto image = Image(stored, &size);
  // Rename the first entry to an id from the future and fix the CRC.
  image[8] = 200;
  const std::uint32_t crc = framing::ComputeCrc32(std::span(image.data(), size - 4));
  for (int i = 0; i < 4; ++i) {
    image[size - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
  }
  Params p;
  ASSERT_EQ(LoadParams(image, p), ParamLoad::kLoaded);
  EXPECT_FLOAT_EQ(p.speed_ki_per_s, 3.0f);
}

}  // namespace
}  // namespace cyclops::fw
