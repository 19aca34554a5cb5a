// (f) Property: decode(encode(m)) == m for random messages of every type, through the whole
// frame path (nanopb, header, CRC, COBS, streaming decoder). Messages are built field by field
// from the input; equality is judged on the re-encoded bytes, so NaNs compare by bit pattern.

#include <fuzzer/FuzzedDataProvider.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#include "cyclops/link/endpoint.hpp"
#include "fuzz_support.hpp"

namespace {

namespace link = cyclops::link;

void FillString(FuzzedDataProvider& in, char* out, std::size_t capacity) {
  const std::string s = in.ConsumeRandomLengthString(capacity - 1);
  std::memcpy(out, s.c_str(), s.size() + 1);
}

float AnyFloat(FuzzedDataProvider& in) {
  const auto bits = in.ConsumeIntegral<std::uint32_t>();
  float f = 0.0f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

template <class Enum>
Enum AnyEnum(FuzzedDataProvider& in) {
  return static_cast<Enum>(in.ConsumeIntegralInRange<int>(0, 40));
}

cyclops_link_LinkCounters AnyCounters(FuzzedDataProvider& in) {
  cyclops_link_LinkCounters c = cyclops_link_LinkCounters_init_zero;
  for (std::uint32_t* field :
       {&c.frames_ok, &c.crc_errors, &c.cobs_errors, &c.oversize_frames, &c.runt_frames,
        &c.unknown_versions, &c.reserved_flags, &c.unknown_types, &c.decode_errors,
        &c.sequence_lost, &c.sequence_duplicates, &c.sequence_stale, &c.commands_rejected,
        &c.tx_overflows}) {
    *field = in.ConsumeIntegral<std::uint32_t>();
  }
  return c;
}

template <class Message>
void RoundTrip(const Message& message, std::uint16_t sequence) {
  std::uint8_t frame[cyclops::framing::kMaxEncodedFrameSize];
  const std::size_t size = link::EncodeMessageFrame(message, sequence, frame);
  if (size == 0) {
    cyclops::fuzz::Fail("a message of the schema does not fit a frame");
  }
  link::Endpoint rx;
  int delivered = 0;
  rx.Receive(std::span<const std::uint8_t>(frame, size), [&](const link::AnyMessage& m) {
    ++delivered;
    const Message* decoded = link::As<Message>(m);
    if (decoded == nullptr || m.sequence != sequence) {
      cyclops::fuzz::Fail("the frame decoded to another type or sequence");
    }
    std::uint8_t a[cyclops::framing::kMaxPayloadSize];
    std::uint8_t b[cyclops::framing::kMaxPayloadSize];
    const auto na = link::EncodePayload(message, a);
    const auto nb = link::EncodePayload(*decoded, b);
    if (!na || !nb || *na != *nb || std::memcmp(a, b, *na) != 0) {
      cyclops::fuzz::Fail("decode(encode(m)) != m");
    }
  });
  if (delivered != 1) {
    cyclops::fuzz::Fail("the frame was not delivered exactly once");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const auto sequence = in.ConsumeIntegral<std::uint16_t>();
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0: {
      cyclops_link_DriveCommand m = cyclops_link_DriveCommand_init_zero;
      m.sequence = in.ConsumeIntegral<std::uint32_t>();
      m.speed_ref_mps = AnyFloat(in);
      m.steering_rad = AnyFloat(in);
      m.arm = in.ConsumeBool();
      m.estop = in.ConsumeBool();
      m.clear_estop = in.ConsumeBool();
      RoundTrip(m, sequence);
      break;
    }
    case 1: {
      cyclops_link_Telemetry m = cyclops_link_Telemetry_init_zero;
      m.sequence = in.ConsumeIntegral<std::uint32_t>();
      m.mcu_time_us = in.ConsumeIntegral<std::uint64_t>();
      m.mode = AnyEnum<cyclops_link_Mode>(in);
      m.faults = in.ConsumeIntegral<std::uint32_t>();
      for (float* f : {&m.speed_mps, &m.speed_ref_mps, &m.ff_term_mps, &m.p_term_mps, &m.i_term_mps,
                       &m.aw_term_mps, &m.command_mps, &m.steering_rad}) {
        *f = AnyFloat(in);
      }
      m.encoder_count = in.ConsumeIntegral<std::int32_t>();
      m.esc_pulse_us = in.ConsumeIntegral<std::uint32_t>();
      m.servo_pulse_us = in.ConsumeIntegral<std::uint32_t>();
      m.last_command_sequence = in.ConsumeIntegral<std::uint32_t>();
      m.last_command_age_us = in.ConsumeIntegral<std::uint32_t>();
      m.loop_overruns = in.ConsumeIntegral<std::uint32_t>();
      RoundTrip(m, sequence);
      break;
    }
    case 2: {
      cyclops_link_Heartbeat m = cyclops_link_Heartbeat_init_zero;
      m.uptime_ms = in.ConsumeIntegral<std::uint32_t>();
      m.mode = AnyEnum<cyclops_link_Mode>(in);
      m.has_link = in.ConsumeBool();
      if (m.has_link) {
        m.link = AnyCounters(in);
      }
      RoundTrip(m, sequence);
      break;
    }
    case 3: {
      cyclops_link_Hello m = cyclops_link_Hello_init_zero;
      m.protocol_version = in.ConsumeIntegral<std::uint32_t>();
      m.schema_hash = in.ConsumeIntegral<std::uint32_t>();
      FillString(in, m.build_id, sizeof m.build_id);
      m.truck_id = in.ConsumeIntegral<std::uint32_t>();
      m.role = AnyEnum<cyclops_link_Role>(in);
      m.reset_cause = AnyEnum<cyclops_link_ResetCause>(in);
      m.uptime_ms = in.ConsumeIntegral<std::uint32_t>();
      m.session_id = in.ConsumeIntegral<std::uint32_t>();
      RoundTrip(m, sequence);
      break;
    }
    case 4: {
      cyclops_link_ParamSet m = cyclops_link_ParamSet_init_zero;
      m.request_id = in.ConsumeIntegral<std::uint32_t>();
      m.id = AnyEnum<cyclops_link_ParamId>(in);
      m.value = AnyFloat(in);
      RoundTrip(m, sequence);
      break;
    }
    case 5: {
      cyclops_link_ParamGet m = cyclops_link_ParamGet_init_zero;
      m.request_id = in.ConsumeIntegral<std::uint32_t>();
      m.id = AnyEnum<cyclops_link_ParamId>(in);
      m.all = in.ConsumeBool();
      RoundTrip(m, sequence);
      break;
    }
    case 6: {
      cyclops_link_ParamValue m = cyclops_link_ParamValue_init_zero;
      m.request_id = in.ConsumeIntegral<std::uint32_t>();
      m.id = AnyEnum<cyclops_link_ParamId>(in);
      m.value = AnyFloat(in);
      m.status = AnyEnum<cyclops_link_ParamStatus>(in);
      m.min = AnyFloat(in);
      m.max = AnyFloat(in);
      RoundTrip(m, sequence);
      break;
    }
    default: {
      cyclops_link_Log m = cyclops_link_Log_init_zero;
      m.level = AnyEnum<cyclops_link_LogLevel>(in);
      m.uptime_ms = in.ConsumeIntegral<std::uint32_t>();
      FillString(in, m.text, sizeof m.text);
      RoundTrip(m, sequence);
      break;
    }
  }
  return 0;
}
