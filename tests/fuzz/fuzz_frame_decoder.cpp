// (a) The streaming frame decoder on arbitrary bytes. Properties: no crash or UB; every frame
// it delivers re-encodes to a frame that decodes to the same header and payload; every
// delimited, non-empty chunk is reported exactly once, as a frame or as one error, and the
// counters agree with what was reported.

#include <cstdlib>
#include <vector>

#include "cyclops/framing/frame_decoder.hpp"
#include "fuzz_support.hpp"

using cyclops::framing::FrameDecoder;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace framing = cyclops::framing;
  FrameDecoder decoder;
  std::size_t events = 0;
  std::size_t chunk_events = 0;
  std::size_t chunk_length = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const std::uint8_t byte = data[i];
    const FrameDecoder::Event event = decoder.Push(byte);
    if (event != FrameDecoder::Event::kNone) {
      ++events;
      ++chunk_events;
    }
    if (byte == framing::kDelimiter) {
      if (chunk_events != (chunk_length > 0 ? 1u : 0u)) {
        cyclops::fuzz::Fail("a delimited chunk was not reported exactly once");
      }
      chunk_length = 0;
      chunk_events = 0;
    } else {
      ++chunk_length;
    }
    if (event != FrameDecoder::Event::kFrame) {
      continue;
    }
    const framing::Frame& frame = decoder.frame();
    if (frame.payload.size() > framing::kMaxPayloadSize ||
        frame.header.version != framing::kWireVersion || frame.header.flags != 0) {
      cyclops::fuzz::Fail("a delivered frame breaks the frame limits");
    }
    std::uint8_t encoded[framing::kMaxEncodedFrameSize];
    const std::size_t n = framing::EncodeFrame(frame.header, frame.payload, encoded);
    std::uint8_t scratch[framing::kMaxRawFrameSize];
    const framing::ParsedFrame again =
        framing::DecodeFrame(std::span<const std::uint8_t>(encoded, n - 1), scratch);
    if (n == 0 || again.status != framing::FrameStatus::kOk ||
        again.frame.header.sequence != frame.header.sequence ||
        again.frame.header.type != frame.header.type ||
        !std::equal(again.frame.payload.begin(), again.frame.payload.end(), frame.payload.begin(),
                    frame.payload.end())) {
      cyclops::fuzz::Fail("a delivered frame does not re-encode to itself");
    }
  }
  // A trailing chunk without its delimiter is reported at most once (if it overflowed).
  const framing::FrameCounters& c = decoder.counters();
  if (chunk_events > 1 || c.frames_ok + c.errors() != events) {
    cyclops::fuzz::Fail("counters do not match the frames and errors reported");
  }
  return 0;
}
