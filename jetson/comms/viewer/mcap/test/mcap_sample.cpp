// Writes an MCAP file with known channels, counts and times, and the JSON expectation that
// tests/viewers/mcap_check.mjs checks it against, so that an independent reader (@mcap/core)
// reads what McapWriter wrote.
//
//   usage: mcap_sample OUT.mcap EXPECTED.json [--zstd-level N] [--chunk-bytes N] [--sync]
//                      [--broken]
//
// --broken writes what the check must refuse: a foxglove.FrameTransform schema with a property
// Foxglove's lacks and one of the wrong type, and a message without a required property.

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "cyclops/comms/viewer/mcap_writer.hpp"

namespace {

using cyclops::comms::viewer::ChannelId;
using cyclops::comms::viewer::ChannelSpec;
using cyclops::comms::viewer::McapOptions;
using cyclops::comms::viewer::McapWriter;

// Subsets of Foxglove's own schemas (the check compares them with @foxglove/schemas).
constexpr char kFrameTransformSchema[] = R"({
  "title": "foxglove.FrameTransform", "type": "object",
  "properties": {
    "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
    "parent_frame_id": {"type": "string"},
    "child_frame_id": {"type": "string"},
    "translation": {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}},
    "rotation": {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}}
  },
  "required": ["timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"]
})";
constexpr char kBrokenFrameTransformSchema[] = R"({
  "title": "foxglove.FrameTransform", "type": "object",
  "properties": {
    "parent_frame_id": {"type": "string"},
    "child_frame_id": {"type": "string"},
    "speed_mps": {"type": "number"},
    "translation": {"type": "object", "properties": {"x": {"type": "string"}}}
  }
})";
constexpr char kLogSchema[] = R"({
  "title": "foxglove.Log", "type": "object",
  "properties": {
    "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
    "level": {"type": "integer"},
    "message": {"type": "string"},
    "name": {"type": "string"}
  },
  "required": ["timestamp", "level", "message", "name"]
})";
constexpr char kStateSchema[] = R"({
  "title": "cyclops.SampleState", "type": "object",
  "properties": {"truck": {"type": "string"}, "speed_mps": {"type": "number"}, "gap_m": {"type": "number"}},
  "required": ["truck", "speed_mps", "gap_m"]
})";

constexpr std::int64_t kStartNs = 1'000'000'000;

struct Topic {
  ChannelSpec spec;
  int messages;
  std::int64_t period_ns;
  std::int64_t jitter_ns;  // some messages early or late by up to this: out of time order
  ChannelId id = 0;
};

std::string Timestamp(std::int64_t ns) {
  return R"({"sec":)" + std::to_string(ns / 1'000'000'000) + R"(,"nsec":)" +
         std::to_string(ns % 1'000'000'000) + "}";
}

std::string Message(const Topic& topic, int i, std::int64_t log_time_ns, bool broken) {
  const std::string& name = topic.spec.schema_name;
  if (name == "foxglove.FrameTransform") {
    return R"({"timestamp":)" + Timestamp(log_time_ns) +
           R"(,"parent_frame_id":"world","child_frame_id":"lv","translation":{"x":)" +
           std::to_string(0.1 * i) + R"(,"y":0,"z":0},"rotation":{"x":0,"y":0,"z":0,"w":1}})";
  }
  if (name == "foxglove.Log") {
    return R"({"timestamp":)" + Timestamp(log_time_ns) + R"(,"level":2,"message":"event )" +
           std::to_string(i) + R"(","name":"sample"})";
  }
  if (broken && i == 7) {
    return R"({"truck":")" + topic.spec.topic + R"(","speed_mps":0.5})";
  }
  return R"({"truck":")" + topic.spec.topic + R"(","speed_mps":)" + std::to_string(0.01 * i) +
         R"(,"gap_m":0.8})";
}

ChannelSpec Spec(std::string topic, std::string schema_name, std::string schema) {
  ChannelSpec spec;
  spec.topic = std::move(topic);
  spec.schema_name = std::move(schema_name);
  spec.schema = std::move(schema);
  return spec;
}

int Usage() {
  std::fprintf(stderr,
               "usage: mcap_sample OUT.mcap EXPECTED.json [--zstd-level N] [--chunk-bytes N] "
               "[--sync] [--broken]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    return Usage();
  }
  McapOptions options;
  options.chunk_size_bytes = 16 * 1024;  // several chunks, so that a seek can skip some
  bool broken = false;
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--broken") {
      broken = true;
    } else if (arg == "--sync") {
      options.compress_in_background = false;
    } else if (arg == "--zstd-level" && i + 1 < argc) {
      options.zstd_level = std::atoi(argv[++i]);
    } else if (arg == "--chunk-bytes" && i + 1 < argc) {
      options.chunk_size_bytes = static_cast<std::size_t>(std::atoll(argv[++i]));
    } else {
      return Usage();
    }
  }
  auto opened = McapWriter::Open(argv[1], options);
  if (!opened.ok()) {
    std::fprintf(stderr, "mcap_sample: %s\n", opened.status().message().c_str());
    return 1;
  }
  McapWriter& writer = **opened;

  std::vector<Topic> topics = {
      {Spec("/sample/tf", "foxglove.FrameTransform",
            broken ? kBrokenFrameTransformSchema : kFrameTransformSchema),
       1000, 10'000'000, 0},
      {Spec("/sample/lv/state", "cyclops.SampleState", kStateSchema), 500, 20'000'000, 3'000'000},
      {Spec("/sample/fv1/state", "cyclops.SampleState", kStateSchema), 250, 40'000'000, 0},
      {Spec("/sample/log", "foxglove.Log", kLogSchema), 37, 270'000'000, 0},
      {Spec("/sample/idle", "cyclops.SampleState", kStateSchema), 0, 1, 0},
  };
  for (Topic& topic : topics) {
    topic.id = writer.AddChannel(topic.spec);
  }
  writer.AddMetadata("sample", {{"purpose", "mcap_read_by_mcap_core"}});

  // Every topic's messages interleaved by nominal time; a jittered one may land before the
  // message written just ahead of it.
  std::int64_t first_ns = INT64_MAX;
  std::int64_t last_ns = 0;
  std::vector<int> next(topics.size(), 0);
  for (;;) {
    std::size_t pick = topics.size();
    for (std::size_t t = 0; t < topics.size(); ++t) {
      if (next[t] < topics[t].messages &&
          (pick == topics.size() ||
           next[t] * topics[t].period_ns < next[pick] * topics[pick].period_ns)) {
        pick = t;
      }
    }
    if (pick == topics.size()) {
      break;
    }
    Topic& topic = topics[pick];
    const int i = next[pick]++;
    const std::int64_t jitter = topic.jitter_ns == 0 ? 0 : (i * 7919 % 3 - 1) * topic.jitter_ns;
    const std::int64_t log_time_ns = kStartNs + i * topic.period_ns + jitter;
    const std::string data = Message(topic, i, log_time_ns, broken);
    writer.Write(topic.id, log_time_ns, log_time_ns,
                 {reinterpret_cast<const std::uint8_t*>(data.data()), data.size()});
    first_ns = std::min(first_ns, log_time_ns);
    last_ns = std::max(last_ns, log_time_ns);
  }
  const auto status = writer.Close();
  if (!status.ok()) {
    std::fprintf(stderr, "mcap_sample: %s\n", status.message().c_str());
    return 1;
  }

  std::ofstream expected(argv[2]);
  expected << "{\n  \"channels\": [\n";
  for (std::size_t t = 0; t < topics.size(); ++t) {
    const ChannelSpec& spec = topics[t].spec;
    expected << "    {\"topic\": \"" << spec.topic << "\", \"schema_name\": \"" << spec.schema_name
             << "\", \"schema_encoding\": \"" << spec.schema_encoding
             << "\", \"message_encoding\": \"" << spec.message_encoding
             << "\", \"messages\": " << topics[t].messages << "}"
             << (t + 1 < topics.size() ? ",\n" : "\n");
  }
  expected << "  ],\n  \"start_ns\": " << first_ns << ",\n  \"end_ns\": " << last_ns << "\n}\n";
  if (!expected.good()) {
    std::fprintf(stderr, "mcap_sample: cannot write %s\n", argv[2]);
    return 1;
  }
  const auto stats = writer.stats();
  std::printf("mcap_sample: %llu messages in %llu chunks, %llu bytes\n",
              static_cast<unsigned long long>(stats.messages),
              static_cast<unsigned long long>(stats.chunks),
              static_cast<unsigned long long>(stats.bytes_written));
  return 0;
}
