// (b) nanopb decode of every link message type from arbitrary payloads. The first byte picks the
// type. Properties: no crash or UB (strings stay within their max_size, nanopb never writes past
// a struct); a payload that decodes re-encodes, and that encoding is a fixed point: decoding and
// encoding it again gives the same bytes.

#include <cstdlib>
#include <cstring>

#include "cyclops/link/codec.hpp"
#include "fuzz_support.hpp"

namespace {

namespace framing = cyclops::framing;

template <class Message>
bool Decode(std::span<const std::uint8_t> payload, Message& message) {
  pb_istream_t stream = pb_istream_from_buffer(payload.data(), payload.size());
  return pb_decode(&stream, nanopb::MessageDescriptor<Message>::fields(), &message);
}

template <class Message>
std::optional<std::size_t> Encode(const Message& message, std::span<std::uint8_t> out) {
  pb_ostream_t stream = pb_ostream_from_buffer(out.data(), out.size());
  if (!pb_encode(&stream, nanopb::MessageDescriptor<Message>::fields(), &message)) {
    return std::nullopt;
  }
  return stream.bytes_written;
}

template <class Message>
void Check(std::span<const std::uint8_t> payload) {
  Message first{};
  if (!Decode(payload, first)) {
    return;
  }
  std::uint8_t once[framing::kMaxPayloadSize];
  const auto n1 = Encode(first, once);
  if (!n1) {
    cyclops::fuzz::Fail("a decoded message does not fit a frame again");
  }
  Message second{};
  if (!Decode(std::span<const std::uint8_t>(once, *n1), second)) {
    cyclops::fuzz::Fail("a re-encoded message does not decode");
  }
  std::uint8_t twice[framing::kMaxPayloadSize];
  const auto n2 = Encode(second, twice);
  if (!n2 || *n1 != *n2 || std::memcmp(once, twice, *n1) != 0) {
    cyclops::fuzz::Fail("encoding is not a fixed point");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  const std::span<const std::uint8_t> payload(data + 1, size - 1);
  switch (data[0] % 9) {
    case 0:
      Check<cyclops_link_LinkCounters>(payload);
      break;
    case 1:
      Check<cyclops_link_DriveCommand>(payload);
      break;
    case 2:
      Check<cyclops_link_Telemetry>(payload);
      break;
    case 3:
      Check<cyclops_link_Heartbeat>(payload);
      break;
    case 4:
      Check<cyclops_link_Hello>(payload);
      break;
    case 5:
      Check<cyclops_link_ParamSet>(payload);
      break;
    case 6:
      Check<cyclops_link_ParamGet>(payload);
      break;
    case 7:
      Check<cyclops_link_ParamValue>(payload);
      break;
    default:
      Check<cyclops_link_Log>(payload);
      break;
  }
  return 0;
}
