// (e) Differential: the streaming decoder against the whole-buffer decoder, on the same bytes.
// For every delimited chunk both must agree on the verdict and, for a frame, on its contents.
// The first input byte also seeds a chunking of the stream into Endpoint::Receive calls, which
// must give the same messages and counters as one call with everything.

#include <cstdlib>
#include <vector>

#include "cyclops/framing/frame_decoder.hpp"
#include "cyclops/link/endpoint.hpp"
#include "fuzz_support.hpp"

namespace {

namespace framing = cyclops::framing;

struct Verdict {
  framing::FrameStatus status;
  std::uint8_t type;
  std::uint16_t sequence;
  std::vector<std::uint8_t> payload;
  bool operator==(const Verdict&) const = default;
};

struct Summary {
  std::vector<std::uint8_t> types;
  std::vector<std::uint16_t> sequences;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  const std::uint8_t chunk_seed = data[0];
  const std::span<const std::uint8_t> stream(data + 1, size - 1);

  std::vector<Verdict> streaming;
  framing::FrameDecoder decoder;
  for (const std::uint8_t byte : stream) {
    switch (decoder.Push(byte)) {
      case framing::FrameDecoder::Event::kFrame: {
        const framing::Frame& f = decoder.frame();
        streaming.push_back({framing::FrameStatus::kOk,
                             f.header.type,
                             f.header.sequence,
                             {f.payload.begin(), f.payload.end()}});
        break;
      }
      case framing::FrameDecoder::Event::kError:
        streaming.push_back({decoder.last_error(), 0, 0, {}});
        break;
      case framing::FrameDecoder::Event::kNone:
        break;
    }
  }

  std::vector<Verdict> whole;
  std::size_t start = 0;
  for (std::size_t i = 0; i < stream.size(); ++i) {
    if (stream[i] != framing::kDelimiter) {
      continue;
    }
    const auto chunk = stream.subspan(start, i - start);
    start = i + 1;
    if (chunk.empty()) {
      continue;
    }
    std::uint8_t scratch[framing::kMaxRawFrameSize];
    const framing::ParsedFrame p = framing::DecodeFrame(chunk, scratch);
    if (p.status == framing::FrameStatus::kOk) {
      whole.push_back({p.status,
                       p.frame.header.type,
                       p.frame.header.sequence,
                       {p.frame.payload.begin(), p.frame.payload.end()}});
    } else {
      whole.push_back({p.status, 0, 0, {}});
    }
  }
  // A trailing chunk without its delimiter is still pending in the streaming decoder, unless it
  // already overflowed.
  if (!(streaming == whole)) {
    const bool trailing_overflow = streaming.size() == whole.size() + 1 &&
                                   streaming.back().status == framing::FrameStatus::kOversize &&
                                   std::equal(whole.begin(), whole.end(), streaming.begin());
    if (!trailing_overflow) {
      cyclops::fuzz::Fail("streaming and whole-buffer decoders disagree");
    }
  }

  // Chunking must not matter to the endpoint.
  auto receive = [&](bool chunked) {
    cyclops::link::Endpoint endpoint;
    Summary summary;
    auto on_message = [&](const cyclops::link::AnyMessage& m) {
      summary.types.push_back(static_cast<std::uint8_t>(m.type));
      summary.sequences.push_back(m.sequence);
    };
    std::size_t offset = 0;
    std::uint32_t state = chunk_seed * 2654435761u + 1;
    while (offset < stream.size()) {
      state = state * 1103515245u + 12345u;
      const std::size_t n =
          chunked ? std::min<std::size_t>(1 + (state >> 16) % 64, stream.size() - offset)
                  : stream.size();
      endpoint.Receive(stream.subspan(offset, n), on_message);
      offset += n;
    }
    const cyclops_link_LinkCounters c = endpoint.counters();
    return std::make_pair(
        std::make_pair(summary.types, summary.sequences),
        std::vector<std::uint32_t>{c.frames_ok, c.crc_errors, c.cobs_errors, c.oversize_frames,
                                   c.runt_frames, c.unknown_types, c.decode_errors, c.sequence_lost,
                                   c.sequence_stale});
  };
  if (receive(false) != receive(true)) {
    cyclops::fuzz::Fail("chunking changed what the endpoint delivered");
  }
  return 0;
}
