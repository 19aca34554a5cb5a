#pragma once

// Shared by the session harnesses: their inputs are a sequence of records
//   [advance_ms: 1 byte] [length: 1 byte] [length bytes received]
// so a seed can spell out "these bytes arrive, then this much time passes". Whatever does not
// parse as a whole record at the end is fed as one last chunk.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "cyclops/framing/frame.hpp"
#include "cyclops/link/codec.hpp"

namespace cyclops::fuzz {

// A property failed: say which, then crash so the fuzzer keeps the input.
[[noreturn]] inline void Fail(const char* property) {
  std::fprintf(stderr, "fuzz property violated: %s\n", property);
  std::abort();
}

struct Record {
  std::uint32_t advance_ms;
  std::span<const std::uint8_t> bytes;
};

inline std::vector<Record> ParseRecords(const std::uint8_t* data, std::size_t size) {
  std::vector<Record> records;
  std::size_t i = 0;
  while (i + 2 <= size) {
    const std::uint32_t advance = data[i];
    const std::size_t length = data[i + 1];
    i += 2;
    const std::size_t n = length <= size - i ? length : size - i;
    records.push_back({advance, std::span(data + i, n)});
    i += n;
  }
  if (i < size) {
    records.push_back({0, std::span(data + i, size - i)});
  }
  return records;
}

// Every frame in `stream` that passes the framing checks, found by the whole-buffer decoder
// (an implementation independent of the streaming one the sessions use).
struct WholeFrame {
  framing::FrameHeader header;
  std::vector<std::uint8_t> payload;
};

inline std::vector<WholeFrame> WholeBufferFrames(std::span<const std::uint8_t> stream) {
  std::vector<WholeFrame> frames;
  std::size_t start = 0;
  for (std::size_t i = 0; i < stream.size(); ++i) {
    if (stream[i] != framing::kDelimiter) {
      continue;
    }
    std::uint8_t scratch[framing::kMaxRawFrameSize];
    const auto chunk = stream.subspan(start, i - start);
    start = i + 1;
    if (chunk.empty()) {
      continue;
    }
    const framing::ParsedFrame parsed = framing::DecodeFrame(chunk, scratch);
    if (parsed.status == framing::FrameStatus::kOk) {
      frames.push_back(
          {parsed.frame.header, {parsed.frame.payload.begin(), parsed.frame.payload.end()}});
    }
  }
  return frames;
}

template <class Message>
bool FrameDecodesAs(const WholeFrame& frame, Message& message) {
  return frame.header.type == static_cast<std::uint8_t>(link::MessageTraits<Message>::kType) &&
         link::DecodePayload(std::span<const std::uint8_t>(frame.payload), message);
}

}  // namespace cyclops::fuzz
