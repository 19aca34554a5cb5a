#include "cyclops/link/codec.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstring>

#include "cyclops/framing/frame.hpp"

namespace cyclops::link {
namespace {

TEST(Codec, DriveCommandRoundTrips) {
  cyclops_link_DriveCommand in = cyclops_link_DriveCommand_init_zero;
  in.sequence = 123456;
  in.speed_ref_mps = 0.8f;
  in.steering_rad = -0.05f;
  in.arm = true;
  std::array<std::uint8_t, framing::kMaxPayloadSize> buffer{};
  const auto size = EncodePayload(in, buffer);
  ASSERT_TRUE(size.has_value());
  cyclops_link_DriveCommand out = cyclops_link_DriveCommand_init_zero;
  ASSERT_TRUE(DecodePayload(std::span(buffer.data(), *size), out));
  EXPECT_EQ(out.sequence, in.sequence);
  EXPECT_EQ(out.speed_ref_mps, in.speed_ref_mps);
  EXPECT_EQ(out.steering_rad, in.steering_rad);
  EXPECT_TRUE(out.arm);
  EXPECT_FALSE(out.estop);
}

TEST(Codec, AnAllDefaultMessageEncodesToAnEmptyPayload) {
  const cyclops_link_Heartbeat beat = cyclops_link_Heartbeat_init_zero;
  std::array<std::uint8_t, framing::kMaxPayloadSize> buffer{};
  EXPECT_EQ(EncodePayload(beat, buffer), std::optional<std::size_t>(0));
  std::array<std::uint8_t, framing::kMaxEncodedFrameSize> frame{};
  EXPECT_GT(EncodeMessageFrame(beat, 0, frame), 0u);
}

TEST(Codec, AFullTelemetryFitsOneFrame) {
  cyclops_link_Telemetry t = cyclops_link_Telemetry_init_zero;
  // Worst case: every varint at its longest, every float non-zero.
  t.sequence = 0xFFFFFFFFu;
  t.mcu_time_us = 0xFFFFFFFFFFFFFFFFull;
  t.mode = cyclops_link_Mode_MODE_ESTOP;
  t.faults = 0xFFFFFFFFu;
  t.encoder_count = -2147483647 - 1;
  t.speed_mps = t.speed_ref_mps = t.ff_term_mps = t.p_term_mps = t.i_term_mps = t.aw_term_mps =
      t.command_mps = t.steering_rad = -1.0f;
  t.esc_pulse_us = t.servo_pulse_us = t.last_command_sequence = t.last_command_age_us =
      t.loop_overruns = 0xFFFFFFFFu;
  std::array<std::uint8_t, framing::kMaxPayloadSize> buffer{};
  const auto size = EncodePayload(t, buffer);
  ASSERT_TRUE(size.has_value());
  EXPECT_LE(*size, static_cast<std::size_t>(cyclops_link_Telemetry_size));
  cyclops_link_Heartbeat beat = cyclops_link_Heartbeat_init_zero;
  beat.uptime_ms = 0xFFFFFFFFu;
  beat.mode = cyclops_link_Mode_MODE_ESTOP;
  beat.has_link = true;
  std::memset(&beat.link, 0xFF, sizeof beat.link);
  const auto beat_size = EncodePayload(beat, buffer);
  ASSERT_TRUE(beat_size.has_value());
  EXPECT_LE(*beat_size, static_cast<std::size_t>(cyclops_link_Heartbeat_size));
}

// DecodePayload resets a message by zeroing it, which is right only while every default in the
// schema is zero: a zeroed message must encode exactly as the default one, to nothing.
template <LinkMessage Message>
bool DefaultIsZero(const Message& init_default) {
  Message zeroed;
  std::memset(&zeroed, 0, sizeof zeroed);
  std::array<std::uint8_t, framing::kMaxPayloadSize> buffer{};
  return EncodePayload(zeroed, buffer) == std::optional<std::size_t>(0) &&
         EncodePayload(init_default, buffer) == std::optional<std::size_t>(0);
}

TEST(Codec, EveryDefaultIsZero) {
  EXPECT_TRUE(DefaultIsZero(cyclops_link_DriveCommand(cyclops_link_DriveCommand_init_default)));
  EXPECT_TRUE(DefaultIsZero(cyclops_link_Telemetry(cyclops_link_Telemetry_init_default)));
  EXPECT_TRUE(DefaultIsZero(cyclops_link_Heartbeat(cyclops_link_Heartbeat_init_default)));
  EXPECT_TRUE(DefaultIsZero(cyclops_link_Hello(cyclops_link_Hello_init_default)));
  EXPECT_TRUE(DefaultIsZero(cyclops_link_ParamSet(cyclops_link_ParamSet_init_default)));
  EXPECT_TRUE(DefaultIsZero(cyclops_link_ParamGet(cyclops_link_ParamGet_init_default)));
  EXPECT_TRUE(DefaultIsZero(cyclops_link_ParamValue(cyclops_link_ParamValue_init_default)));
  EXPECT_TRUE(DefaultIsZero(cyclops_link_ParamSave(cyclops_link_ParamSave_init_default)));
  EXPECT_TRUE(DefaultIsZero(cyclops_link_Log(cyclops_link_Log_init_default)));
}

TEST(Codec, ATooLongBuildIdFailsToDecodeCleanly) {
  // Field 3 (build_id), length 60: beyond the 40 characters link.options allows.
  std::array<std::uint8_t, 62> payload{};
  payload[0] = (3 << 3) | 2;
  payload[1] = 60;
  std::memset(payload.data() + 2, 'x', 60);
  cyclops_link_Hello hello = cyclops_link_Hello_init_zero;
  EXPECT_FALSE(DecodePayload(std::span<const std::uint8_t>(payload), hello));
}

TEST(Codec, UnknownFieldsAreSkipped) {
  // Field 15 (unknown), varint 1; then field 1 (sequence) = 7.
  const std::array<std::uint8_t, 4> payload = {(15 << 3) | 0, 1, (1 << 3) | 0, 7};
  cyclops_link_DriveCommand command = cyclops_link_DriveCommand_init_zero;
  ASSERT_TRUE(DecodePayload(std::span<const std::uint8_t>(payload), command));
  EXPECT_EQ(command.sequence, 7u);
}

TEST(Codec, MessageTypesAreTheDocumentedNumbers) {
  EXPECT_EQ(static_cast<int>(MessageTraits<cyclops_link_DriveCommand>::kType), 1);
  EXPECT_EQ(static_cast<int>(MessageTraits<cyclops_link_Telemetry>::kType), 2);
  EXPECT_EQ(static_cast<int>(MessageTraits<cyclops_link_Heartbeat>::kType), 3);
  EXPECT_EQ(static_cast<int>(MessageTraits<cyclops_link_Hello>::kType), 4);
  EXPECT_EQ(static_cast<int>(MessageTraits<cyclops_link_ParamSet>::kType), 5);
  EXPECT_EQ(static_cast<int>(MessageTraits<cyclops_link_ParamGet>::kType), 6);
  EXPECT_EQ(static_cast<int>(MessageTraits<cyclops_link_ParamValue>::kType), 7);
  EXPECT_EQ(static_cast<int>(MessageTraits<cyclops_link_Log>::kType), 8);
  EXPECT_EQ(static_cast<int>(MessageTraits<cyclops_link_ParamSave>::kType), 9);
  EXPECT_FALSE(IsKnownMessageType(0));
  EXPECT_FALSE(IsKnownMessageType(10));
}

}  // namespace
}  // namespace cyclops::link
