#pragma once

// A run's channels as an MCAP file (https://mcap.dev/spec), the format Foxglove opens and seeks
// in: messages in chunks (zstd-compressed unless told otherwise), each chunk followed by its
// message indexes, and a summary at the end (schemas, channels, statistics, chunk and metadata
// indexes, with summary offsets) so that a reader finds any time without reading the data.
//
// One thread (the simulator's) calls AddChannel, Write and AddMetadata. Write only encodes the
// record into the open chunk; full chunks are compressed and written by a worker thread, which
// the caller waits for only when several chunks are already pending, so memory stays bounded.

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "cyclops/common/status.hpp"
#include "cyclops/comms/viewer/viewer_sink.hpp"

namespace cyclops::comms::viewer {

namespace mcap_detail {
class ChunkBuilder;
class ChunkPipeline;
class McapOutput;
}  // namespace mcap_detail

struct McapOptions {
  std::string profile;  // the Header's profile ("" for none)
  std::string library = "cyclops";
  std::size_t chunk_size_bytes = 1 << 20;  // uncompressed records per chunk before it is closed
  int zstd_level = 1;                      // 0: chunks stored uncompressed
  // Compress and write full chunks on a worker thread (bounded: the caller waits while about
  // four chunks are pending); false: on the caller's thread, inside Write.
  bool compress_in_background = true;
};

struct McapStats {
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;                                 // chunks written to the file so far
  std::uint64_t bytes_written = 0;                          // bytes handed to the file so far
  std::map<ChannelId, std::uint64_t> messages_per_channel;  // every channel added, 0 included
  // Writes not recorded: an unknown channel, a negative time, or after Close.
  std::uint64_t refused = 0;
};

class McapWriter final : public ViewerSink {
 public:
  // Creates (truncates) `path` and writes the magic and the Header. Refuses options it cannot
  // honour (chunk_size_bytes 0, a zstd level out of range) and a path it cannot create.
  static Result<std::unique_ptr<McapWriter>> Open(const std::string& path,
                                                  McapOptions options = {});
  ~McapWriter() override;  // closes the file if Close was not called
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Writes a Schema record (once per distinct name, encoding and text; none for a channel whose
  // schema name and text are both empty) and a Channel record. Returns 0, not an id, after Close
  // or when all 65535 ids are taken.
  ChannelId AddChannel(const ChannelSpec& channel) override;
  // Times are nanoseconds, as MCAP's log_time and publish_time; messages may come out of time
  // order. An unknown channel or a negative time is counted in stats().refused, not written.
  void Write(ChannelId channel, std::int64_t log_time_ns, std::int64_t publish_time_ns,
             std::span<const std::uint8_t> data) override;
  // A Metadata record in the data section, indexed in the summary (e.g. the scenario and seed).
  void AddMetadata(const std::string& name, const std::map<std::string, std::string>& entries);
  // Writes the last chunk, DataEnd, the summary, summary offsets, Footer and closing magic, and
  // closes the file. Returns the first I/O error of the whole write (the same on a second call).
  Status Close();
  McapStats stats() const;

 private:
  struct Channel {
    std::uint32_t next_sequence = 0;
    std::uint64_t messages = 0;
  };

  McapWriter(McapOptions options, std::unique_ptr<mcap_detail::McapOutput> output);
  std::uint16_t SchemaIdFor(const ChannelSpec& channel);
  void CloseChunk();

  McapOptions options_;
  std::unique_ptr<mcap_detail::McapOutput> output_;
  std::unique_ptr<mcap_detail::ChunkPipeline> pipeline_;
  std::unique_ptr<mcap_detail::ChunkBuilder> chunk_;  // the open chunk
  std::map<std::tuple<std::string, std::string, std::string>, std::uint16_t> schema_ids_;
  std::vector<Channel> channels_;  // channel id i at i - 1
  // The Schema and Channel records again, for the summary.
  std::vector<std::uint8_t> summary_schemas_;
  std::vector<std::uint8_t> summary_channels_;
  std::uint32_t metadata_count_ = 0;
  std::uint64_t messages_ = 0;
  std::uint64_t refused_ = 0;
  std::uint64_t message_start_time_ns_ = 0;
  std::uint64_t message_end_time_ns_ = 0;
  bool closed_ = false;
  Status close_status_;
};

}  // namespace cyclops::comms::viewer
