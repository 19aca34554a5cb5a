// Property tests over random messages (fixed seed, so failures reproduce): every message of
// every type survives the whole frame path, every single-bit corruption of a frame is caught,
// and a decoder fed random noise is back in step at the next frame. The fuzz harnesses explore
// the same properties without bounds; these run on every build.

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "cyclops/link/endpoint.hpp"

namespace cyclops::link {
namespace {

class RandomMessages {
 public:
  explicit RandomMessages(std::uint32_t seed) : rng_(seed) {}

  std::uint32_t U32() { return static_cast<std::uint32_t>(rng_()); }
  float F32() {
    // Mostly ordinary values, sometimes any bit pattern (NaNs and infinities included).
    if (rng_() % 4 == 0) {
      const std::uint32_t bits = U32();
      float f = 0.0f;
      std::memcpy(&f, &bits, sizeof f);
      return f;
    }
    return std::uniform_real_distribution<float>(-10.0f, 10.0f)(rng_);
  }
  bool Bool() { return (rng_() & 1u) != 0; }
  void Text(char* out, std::size_t capacity) {
    const std::size_t n = rng_() % capacity;
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = static_cast<char>(' ' + rng_() % 95);
    }
    out[n] = '\0';
  }

  cyclops_link_DriveCommand Drive() {
    cyclops_link_DriveCommand m = cyclops_link_DriveCommand_init_zero;
    m.sequence = U32();
    m.speed_ref_mps = F32();
    m.steering_rad = F32();
    m.arm = Bool();
    m.estop = Bool();
    m.clear_estop = Bool();
    return m;
  }
  cyclops_link_Telemetry Telemetry() {
    cyclops_link_Telemetry m = cyclops_link_Telemetry_init_zero;
    m.sequence = U32();
    m.mcu_time_us = (static_cast<std::uint64_t>(U32()) << 32) | U32();
    m.mode = static_cast<cyclops_link_Mode>(rng_() % 5);
    m.faults = U32();
    m.speed_mps = F32();
    m.encoder_count = static_cast<std::int32_t>(U32());
    m.speed_ref_mps = F32();
    m.ff_term_mps = F32();
    m.p_term_mps = F32();
    m.i_term_mps = F32();
    m.aw_term_mps = F32();
    m.command_mps = F32();
    m.esc_pulse_us = U32() % 3000;
    m.servo_pulse_us = U32() % 3000;
    m.steering_rad = F32();
    m.last_command_sequence = U32();
    m.last_command_age_us = U32();
    m.loop_overruns = U32();
    return m;
  }
  cyclops_link_Heartbeat Heartbeat() {
    cyclops_link_Heartbeat m = cyclops_link_Heartbeat_init_zero;
    m.uptime_ms = U32();
    m.mode = static_cast<cyclops_link_Mode>(rng_() % 5);
    m.has_link = Bool();
    m.link.frames_ok = U32();
    m.link.crc_errors = U32();
    m.link.tx_overflows = U32();
    return m;
  }
  cyclops_link_Hello Hello() {
    cyclops_link_Hello m = cyclops_link_Hello_init_zero;
    m.protocol_version = U32();
    m.schema_hash = U32();
    Text(m.build_id, sizeof m.build_id);
    m.truck_id = U32() % 16;
    m.role = static_cast<cyclops_link_Role>(rng_() % 3);
    m.reset_cause = static_cast<cyclops_link_ResetCause>(rng_() % 8);
    m.uptime_ms = U32();
    m.session_id = U32();
    return m;
  }
  cyclops_link_ParamValue ParamValue() {
    cyclops_link_ParamValue m = cyclops_link_ParamValue_init_zero;
    m.request_id = U32();
    m.id = static_cast<cyclops_link_ParamId>(rng_() % 26);
    m.value = F32();
    m.status = static_cast<cyclops_link_ParamStatus>(rng_() % 6);
    m.min = F32();
    m.max = F32();
    return m;
  }
  cyclops_link_Log Log() {
    cyclops_link_Log m = cyclops_link_Log_init_zero;
    m.level = static_cast<cyclops_link_LogLevel>(rng_() % 4);
    m.uptime_ms = U32();
    Text(m.text, sizeof m.text);
    return m;
  }

 private:
  std::mt19937 rng_;
};

std::vector<std::uint8_t> Payload(const auto& message) {
  std::vector<std::uint8_t> out(framing::kMaxPayloadSize);
  out.resize(EncodePayload(message, out).value());
  return out;
}

// Encodes, frames, deframes and decodes `message`; returns what came out.
template <LinkMessage Message>
std::vector<AnyMessage> ThroughTheWire(const Message& message, Endpoint& tx, Endpoint& rx) {
  const auto frame = tx.Encode(message);
  std::vector<AnyMessage> out;
  rx.Receive(frame, [&](const AnyMessage& m) { out.push_back(m); });
  return out;
}

template <LinkMessage Message>
void ExpectRoundTrip(const Message& message, Endpoint& tx, Endpoint& rx) {
  const auto out = ThroughTheWire(message, tx, rx);
  ASSERT_EQ(out.size(), 1u);
  const Message* decoded = As<Message>(out[0]);
  ASSERT_NE(decoded, nullptr);
  // Equal encodings: field by field, with NaNs compared by their bits.
  EXPECT_EQ(Payload(*decoded), Payload(message));
}

TEST(LinkProperty, RandomMessagesOfEveryTypeRoundTrip) {
  RandomMessages random(20261214);
  Endpoint tx;
  Endpoint rx;
  for (int i = 0; i < 2000; ++i) {
    ExpectRoundTrip(random.Drive(), tx, rx);
    ExpectRoundTrip(random.Telemetry(), tx, rx);
    ExpectRoundTrip(random.Heartbeat(), tx, rx);
    ExpectRoundTrip(random.Hello(), tx, rx);
    ExpectRoundTrip(random.ParamValue(), tx, rx);
    ExpectRoundTrip(random.Log(), tx, rx);
  }
  EXPECT_EQ(rx.counters().frames_ok, 12000u);
  EXPECT_EQ(rx.counters().sequence_lost, 0u);
}

TEST(LinkProperty, EverySingleBitCorruptionIsDetected) {
  RandomMessages random(7);
  for (int i = 0; i < 40; ++i) {
    Endpoint tx;
    const auto span = i % 2 == 0 ? tx.Encode(random.Drive()) : tx.Encode(random.Telemetry());
    const std::vector<std::uint8_t> frame(span.begin(), span.end());
    for (std::size_t bit = 0; bit < (frame.size() - 1) * 8; ++bit) {
      std::vector<std::uint8_t> corrupted = frame;
      corrupted[bit / 8] = static_cast<std::uint8_t>(corrupted[bit / 8] ^ (1u << (bit % 8)));
      Endpoint rx;
      std::size_t delivered = 0;
      rx.Receive(corrupted, [&](const AnyMessage&) { ++delivered; });
      ASSERT_EQ(delivered, 0u) << "frame " << i << " bit " << bit;
    }
  }
}

TEST(LinkProperty, RandomNoiseNeverDerailsTheNextFrame) {
  std::mt19937 rng(99);
  RandomMessages random(99);
  Endpoint rx;
  std::size_t delivered = 0;
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<std::uint8_t> noise(rng() % 1000);
    for (auto& b : noise) {
      b = static_cast<std::uint8_t>(rng());
    }
    rx.Receive(noise, [](const AnyMessage&) {});
    Endpoint tx;
    const auto frame = tx.EncodeAfterDelimiter(random.Drive());
    rx.Receive(frame, [&](const AnyMessage& m) {
      delivered += m.type == MessageType::kDriveCommand ? 1 : 0;
    });
  }
  // Noise can by chance carry a valid DriveCommand frame of its own; never lose ours.
  EXPECT_GE(delivered, 500u);
}

}  // namespace
}  // namespace cyclops::link
