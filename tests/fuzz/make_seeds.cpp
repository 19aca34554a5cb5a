// Writes the fuzz seed corpora (tests/fuzz/corpus/<harness>/seeds/) from the bad-input list of
// shared/reference/firmware-and-link.md §4.6, so that each harness starts from inputs that
// reach its deep states. Run after a schema change:
//   build/host/tests/make_fuzz_seeds tests/fuzz/corpus

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "cyclops/framing/crc32.hpp"
#include "cyclops/link/endpoint.hpp"

namespace {

namespace framing = cyclops::framing;
namespace link = cyclops::link;
using Bytes = std::vector<std::uint8_t>;

std::filesystem::path g_root;

void Write(const std::string& harness, const std::string& name, const Bytes& bytes) {
  const std::filesystem::path dir = g_root / harness / "seeds";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

Bytes Cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) {
    out.insert(out.end(), p.begin(), p.end());
  }
  return out;
}

template <class Message>
Bytes Frame(link::Endpoint& tx, const Message& m) {
  const auto s = tx.Encode(m);
  return {s.begin(), s.end()};
}

Bytes RawFrame(std::uint8_t version, std::uint8_t type, std::uint16_t sequence, std::uint8_t flags,
               const Bytes& payload) {
  Bytes out(framing::kMaxEncodedFrameSize);
  out.resize(framing::EncodeFrame({version, type, sequence, flags}, payload, out));
  return out;
}

Bytes Cobs(const Bytes& raw) {
  Bytes out(framing::CobsMaxEncodedSize(raw.size()));
  out.resize(framing::CobsEncode(raw, out));
  out.push_back(0);
  return out;
}

cyclops_link_Hello HostHello(std::uint32_t schema = link::kSchemaHash) {
  cyclops_link_Hello h = link::HostHello(0x11223344u);
  h.schema_hash = schema;
  std::strcpy(h.build_id, "seed");
  return h;
}

cyclops_link_Hello FirmwareHello(std::uint32_t session, std::uint32_t schema = link::kSchemaHash) {
  cyclops_link_Hello h = HostHello(schema);
  h.role = cyclops_link_Role_ROLE_FIRMWARE;
  h.session_id = session;
  h.truck_id = 0;
  return h;
}

cyclops_link_DriveCommand Drive(std::uint32_t sequence, float speed, bool arm = false) {
  cyclops_link_DriveCommand c = cyclops_link_DriveCommand_init_zero;
  c.sequence = sequence;
  c.speed_ref_mps = speed;
  c.steering_rad = 0.1f;
  c.arm = arm;
  return c;
}

cyclops_link_Telemetry Telemetry(std::uint32_t ack) {
  cyclops_link_Telemetry t = cyclops_link_Telemetry_init_zero;
  t.sequence = ack;
  t.mode = cyclops_link_Mode_MODE_ARMED;
  t.speed_mps = 0.5f;
  t.last_command_sequence = ack;
  t.last_command_age_us = 1000;
  return t;
}

// Session harness records: [advance_ms][length][bytes], long byte runs split across records.
Bytes Records(const std::vector<std::pair<std::uint8_t, Bytes>>& steps) {
  Bytes out;
  for (const auto& [advance, bytes] : steps) {
    std::size_t i = 0;
    do {
      const std::size_t n = std::min<std::size_t>(255, bytes.size() - i);
      out.push_back(i + n == bytes.size() ? advance : 0);
      out.push_back(static_cast<std::uint8_t>(n));
      out.insert(out.end(), bytes.begin() + static_cast<long>(i),
                 bytes.begin() + static_cast<long>(i + n));
      i += n;
    } while (i < bytes.size());
  }
  return out;
}

void StreamSeeds(const std::string& harness, std::uint8_t prefix) {
  link::Endpoint tx;
  auto w = [&](const std::string& name, const Bytes& b) {
    Bytes with_prefix = b;
    if (prefix != 0xFF) {
      with_prefix.insert(with_prefix.begin(), prefix);
    }
    Write(harness, name, with_prefix);
  };
  const Bytes good = Frame(tx, Drive(1, 0.5f, true));
  w("valid_drive", good);
  w("valid_telemetry", Frame(tx, Telemetry(3)));
  w("valid_hello", Frame(tx, HostHello()));
  w("empty_frames", Bytes{0, 0, 0, 0});
  w("delimiter_flood", Cat({Bytes(300, 0), good, Bytes(300, 0)}));
  w("no_delimiter_overflow", Cat({Bytes(600, 0x55), Bytes{0}, good}));
  w("code_past_end", Cat({Bytes{0x09, 0x01, 0x02, 0x00}, good}));
  w("ff_runs", Cat({Bytes(260, 0xFF), Bytes{0}, good}));
  for (std::size_t raw : {248u, 249u, 250u, 254u, 255u, 256u}) {
    w("raw_size_" + std::to_string(raw), Cat({Cobs(Bytes(raw, 0x5A)), good}));
  }
  const Bytes max_payload = RawFrame(1, 2, 7, 0, Bytes(framing::kMaxPayloadSize, 0x00));
  w("max_payload_zeros", max_payload);
  Bytes truncated(good.begin(), good.begin() + 6);
  truncated.push_back(0);
  w("zero_inside_block", Cat({truncated, good}));
  w("leading_junk", Cat({Bytes{0x13, 0x37, 0xC0, 0xDE, 0x7E, 0x7D}, good, good}));
  w("runt", Cat({Cobs(Bytes{1, 1, 0, 0}), good}));
  Bytes flipped = good;
  flipped[4] ^= 0x10;
  w("bit_flip", Cat({flipped, good}));
  Bytes crc_over_garbage = {0xDE, 0xAD, 0xBE, 0xEF, 0x42};
  const std::uint32_t crc = framing::ComputeCrc32(crc_over_garbage);
  for (int s = 0; s < 32; s += 8) {
    crc_over_garbage.push_back(static_cast<std::uint8_t>(crc >> s));
  }
  w("crc_over_garbage", Cobs(crc_over_garbage));
  w("unknown_version", RawFrame(7, 1, 0, 0, {0x08, 0x01}));
  w("unknown_type", RawFrame(1, 200, 0, 0, {0x08, 0x01}));
  w("reserved_flags", RawFrame(1, 1, 0, 0x40, {0x08, 0x01}));
  w("sequence_wrap", Cat({RawFrame(1, 3, 0xFFFF, 0, {}), RawFrame(1, 3, 0, 0, {})}));
  w("sequence_duplicate", Cat({RawFrame(1, 3, 5, 0, {}), RawFrame(1, 3, 5, 0, {})}));
  w("sequence_old", Cat({RawFrame(1, 3, 500, 0, {}), RawFrame(1, 3, 400, 0, {})}));
  w("sequence_jump", Cat({RawFrame(1, 3, 1, 0, {}), RawFrame(1, 3, 30000, 0, {})}));
  Bytes burst;
  for (std::uint32_t i = 0; i < 40; ++i) {
    const Bytes f = Frame(tx, Drive(10 + i, 1.0f));
    burst.insert(burst.end(), f.begin(), f.end());
  }
  w("burst", burst);
}

void NanopbSeeds() {
  // First byte: message type selector of fuzz_nanopb_decode (1 DriveCommand, 2 Telemetry, 4
  // Hello, 5 ParamSet, 8 Log, 0 LinkCounters).
  auto w = [&](const std::string& name, std::uint8_t type, const Bytes& payload) {
    Write("nanopb_decode", name, Cat({Bytes{type}, payload}));
  };
  w("drive_valid", 1, {0x08, 0x05, 0x15, 0x00, 0x00, 0x80, 0x3F, 0x20, 0x01});
  w("truncated_varint", 1, {0x08, 0x80, 0x80});
  w("varint_11_bytes", 1, {0x08, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01});
  w("varint64_into_uint32", 1, {0x08, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F});
  w("negative_int32_10_bytes", 2,
    {0x30, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01});
  w("wrong_wire_type", 1, {0x0A, 0x01, 0x00});  // sequence as length-delimited
  w("length_past_end", 4, {0x1A, 0x30, 'a', 'b'});
  w("nested_length_overflow", 2, {0x9A, 0x01, 0x7F, 0x08, 0x01});
  Bytes long_string = {0x1A, 0x50};
  long_string.insert(long_string.end(), 0x50, 'x');
  w("string_beyond_max_size", 4, long_string);
  Bytes log_text = {0x1A, 0xA1, 0x01};
  log_text.insert(log_text.end(), 0xA1, 'y');
  w("log_text_beyond_max_size", 8, log_text);
  w("unknown_field", 1, {0x78, 0x01, 0x08, 0x07});
  w("duplicate_field", 1, {0x08, 0x01, 0x08, 0x02});
  w("tag_zero", 1, {0x00, 0x01});
  w("field_above_2_29", 1, {0xF8, 0xFF, 0xFF, 0xFF, 0x0F, 0x01});
  w("enum_out_of_range", 2, {0x18, 0x63});
  w("float_short", 5, {0x1D, 0x00, 0x00});
  w("fixed32_short", 4, {0x15, 0x01, 0x02});
  w("counters", 0, {0x08, 0x01, 0x10, 0x02});
  w("empty", 2, {});
}

void FirmwareSessionSeeds() {
  auto w = [&](const std::string& name, const std::vector<std::pair<std::uint8_t, Bytes>>& steps) {
    Write("firmware_session", name, Records(steps));
  };
  link::Endpoint host;
  const Bytes hello = Cat({Bytes{0}, Frame(host, HostHello())});
  w("arm_and_drive", {{5, hello},
                      {20, Frame(host, Drive(1, 0.8f, true))},
                      {20, Frame(host, Drive(2, 0.8f))},
                      {200, Frame(host, Drive(3, 0.8f))}});
  link::Endpoint h2;
  w("drive_without_hello",
    {{20, Frame(h2, Drive(1, 0.8f, true))}, {200, Frame(h2, Drive(2, 1.0f))}});
  link::Endpoint h3;
  w("hello_bad_schema", {{5, Cat({Bytes{0}, Frame(h3, HostHello(link::kSchemaHash ^ 1))})},
                         {50, Frame(h3, Drive(1, 0.8f, true))}});
  link::Endpoint h4;
  w("non_finite", {{5, Cat({Bytes{0}, Frame(h4, HostHello())})},
                   {10, Frame(h4, Drive(1, std::numeric_limits<float>::quiet_NaN(), true))},
                   {10, Frame(h4, Drive(2, std::numeric_limits<float>::infinity(), true))},
                   {10, Frame(h4, Drive(3, std::numeric_limits<float>::denorm_min(), true))},
                   {10, Frame(h4, Drive(4, 1e30f, true))}});
  link::Endpoint h5;
  cyclops_link_DriveCommand stop = Drive(3, 1.0f);
  stop.estop = true;
  cyclops_link_DriveCommand clear = Drive(4, 1.0f, true);
  clear.clear_estop = true;
  cyclops_link_DriveCommand both = Drive(5, 1.0f, true);
  both.estop = true;
  both.clear_estop = true;
  w("estop_races", {{5, Cat({Bytes{0}, Frame(h5, HostHello())})},
                    {10, Frame(h5, Drive(1, 1.0f, true))},
                    {0, Frame(h5, stop)},
                    {0, Frame(h5, clear)},
                    {10, Frame(h5, both)},
                    {10, Frame(h5, Drive(6, 1.0f, true))}});
  link::Endpoint h6;
  w("stale_and_timeouts", {{5, Cat({Bytes{0}, Frame(h6, HostHello())})},
                           {10, Frame(h6, Drive(10, 1.0f, true))},
                           {150, Frame(h6, Drive(10, 1.0f))},
                           {255, Frame(h6, Drive(9, 1.0f))},
                           {255, Frame(h6, Drive(11, 1.0f))}});
  link::Endpoint h7;
  cyclops_link_ParamSet set = cyclops_link_ParamSet_init_zero;
  set.request_id = 1;
  set.id = cyclops_link_ParamId_PARAM_SPEED_KP;
  set.value = 1e9f;
  cyclops_link_ParamSet period = set;
  period.id = cyclops_link_ParamId_PARAM_LOOP_PERIOD_MS;
  period.value = 0.0f;
  cyclops_link_ParamSet nan = set;
  nan.value = std::numeric_limits<float>::quiet_NaN();
  cyclops_link_ParamGet all = cyclops_link_ParamGet_init_zero;
  all.all = true;
  w("param_writes", {{5, Cat({Bytes{0}, Frame(h7, HostHello())})},
                     {1, Frame(h7, set)},
                     {1, Frame(h7, period)},
                     {1, Frame(h7, nan)},
                     {1, Frame(h7, all)},
                     {30, Frame(h7, Drive(1, 0.5f, true))}});
  link::Endpoint h8;
  Bytes burst;
  for (std::uint32_t i = 1; i <= 30; ++i) {
    const Bytes f = Frame(h8, Drive(i, 0.5f, i == 1));
    burst.insert(burst.end(), f.begin(), f.end());
  }
  w("burst_faster_than_the_loop", {{0, Cat({Bytes{0}, Frame(h8, HostHello())})}, {50, burst}});
}

void JetsonSessionSeeds() {
  auto w = [&](const std::string& name, const std::vector<std::pair<std::uint8_t, Bytes>>& steps) {
    Write("jetson_session", name, Records(steps));
  };
  link::Endpoint fw;
  w("boot_then_telemetry", {{5, Cat({Bytes{0}, Frame(fw, FirmwareHello(0))})},
                            {20, Frame(fw, Telemetry(1))},
                            {250, Frame(fw, Telemetry(2))}});
  link::Endpoint fw2;
  w("bad_schema", {{5, Cat({Bytes{0}, Frame(fw2, FirmwareHello(0, 0xDEADBEEF))})}});
  link::Endpoint fw3;
  cyclops_link_ParamValue value = cyclops_link_ParamValue_init_zero;
  value.request_id = 1;
  value.id = cyclops_link_ParamId_PARAM_SPEED_KP;
  value.value = 0.8f;
  cyclops_link_Log log = cyclops_link_Log_init_zero;
  std::strcpy(log.text, "mode MODE_ARMED -> MODE_FAILSAFE: command timeout");
  w("params_and_logs",
    {{5, Frame(fw3, value)}, {5, Frame(fw3, log)}, {5, Frame(fw3, Telemetry(9))}});
  link::Endpoint fw4;
  w("unexpected_types", {{5, Frame(fw4, Drive(1, 1.0f, true))}, {5, Frame(fw4, HostHello())}});
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus-root>\n", argv[0]);
    return 2;
  }
  g_root = argv[1];
  StreamSeeds("frame_decoder", 0xFF);
  StreamSeeds("differential", 0x2A);
  NanopbSeeds();
  FirmwareSessionSeeds();
  JetsonSessionSeeds();
  // The round-trip harness builds messages from any bytes; a few lengths are enough.
  for (std::size_t n : {0u, 8u, 64u, 200u}) {
    Bytes b(n);
    for (std::size_t i = 0; i < n; ++i) {
      b[i] = static_cast<std::uint8_t>(i * 131 + 7);
    }
    Write("roundtrip", "bytes_" + std::to_string(n), b);
  }
  std::printf("seeds written under %s\n", g_root.c_str());
  return 0;
}
