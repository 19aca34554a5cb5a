#include "cyclops/comms/viewer/mcap_writer.hpp"

#include <zstd.h>

#include <algorithm>
#include <limits>
#include <utility>

#include "chunk_builder.hpp"
#include "chunk_pipeline.hpp"
#include "mcap_output.hpp"
#include "mcap_records.hpp"

namespace cyclops::comms::viewer {

using mcap_detail::Bytes;

namespace {

// Room for the chunk's last message past the threshold, so that a typical one does not make
// the buffer grow.
constexpr std::size_t kChunkSlackBytes = std::size_t{64} * 1024;

}  // namespace

Result<std::unique_ptr<McapWriter>> McapWriter::Open(const std::string& path, McapOptions options) {
  if (options.chunk_size_bytes == 0) {
    return Status(StatusCode::kInvalidArgument, "MCAP chunk_size_bytes must be positive");
  }
  if (options.zstd_level < 0 || options.zstd_level > ZSTD_maxCLevel()) {
    return Status(StatusCode::kInvalidArgument,
                  "MCAP zstd_level " + std::to_string(options.zstd_level) + " is outside [0, " +
                      std::to_string(ZSTD_maxCLevel()) + "] (0: uncompressed)");
  }
  auto output =
      mcap_detail::McapOutput::Open(path, options.zstd_level, options.profile, options.library);
  if (!output.ok()) {
    return output.status();
  }
  return std::unique_ptr<McapWriter>(new McapWriter(std::move(options), std::move(*output)));
}

McapWriter::McapWriter(McapOptions options, std::unique_ptr<mcap_detail::McapOutput> output)
    : options_(std::move(options)), output_(std::move(output)) {
  pipeline_ = std::make_unique<mcap_detail::ChunkPipeline>(
      *output_, options_.compress_in_background, options_.chunk_size_bytes + kChunkSlackBytes);
  chunk_ = pipeline_->TakeEmptyChunk();
}

McapWriter::~McapWriter() {
  // A destructor cannot report: a caller who cares about the file calls Close first.
  (void)Close();
}

std::uint16_t McapWriter::SchemaIdFor(const ChannelSpec& channel) {
  if (channel.schema_name.empty() && channel.schema.empty()) {
    return 0;  // MCAP's "no schema"
  }
  auto key = std::make_tuple(channel.schema_name, channel.schema_encoding, channel.schema);
  if (const auto found = schema_ids_.find(key); found != schema_ids_.end()) {
    return found->second;
  }
  // Channel ids run out first: there are never more schemas than channels.
  const auto id = static_cast<std::uint16_t>(schema_ids_.size() + 1);
  schema_ids_.emplace(std::move(key), id);
  Bytes record;
  mcap_detail::AppendSchema(record, id, channel.schema_name, channel.schema_encoding,
                            channel.schema);
  summary_schemas_.insert(summary_schemas_.end(), record.begin(), record.end());
  pipeline_->SubmitRecords(std::move(record));
  return id;
}

ChannelId McapWriter::AddChannel(const ChannelSpec& channel) {
  if (closed_ || channels_.size() >= std::numeric_limits<ChannelId>::max()) {
    return 0;
  }
  const std::uint16_t schema_id = SchemaIdFor(channel);
  channels_.emplace_back();
  const auto id = static_cast<ChannelId>(channels_.size());
  Bytes record;
  mcap_detail::AppendChannel(record, id, schema_id, channel.topic, channel.message_encoding, {});
  summary_channels_.insert(summary_channels_.end(), record.begin(), record.end());
  pipeline_->SubmitRecords(std::move(record));
  return id;
}

void McapWriter::Write(ChannelId channel, std::int64_t log_time_ns, std::int64_t publish_time_ns,
                       std::span<const std::uint8_t> data) {
  if (closed_ || channel == 0 || channel > channels_.size() || log_time_ns < 0 ||
      publish_time_ns < 0) {
    ++refused_;
    return;
  }
  Channel& state = channels_[channel - 1];
  const auto log_time = static_cast<std::uint64_t>(log_time_ns);
  chunk_->AddMessage(channel, state.next_sequence++, log_time,
                     static_cast<std::uint64_t>(publish_time_ns), data);
  ++state.messages;
  if (messages_ == 0) {
    message_start_time_ns_ = message_end_time_ns_ = log_time;
  } else {
    message_start_time_ns_ = std::min(message_start_time_ns_, log_time);
    message_end_time_ns_ = std::max(message_end_time_ns_, log_time);
  }
  ++messages_;
  if (chunk_->size_bytes() >= options_.chunk_size_bytes) {
    CloseChunk();
  }
}

void McapWriter::CloseChunk() {
  pipeline_->SubmitChunk(std::move(chunk_));
  chunk_ = pipeline_->TakeEmptyChunk();
}

void McapWriter::AddMetadata(const std::string& name,
                             const std::map<std::string, std::string>& entries) {
  if (closed_) {
    return;
  }
  Bytes record;
  mcap_detail::AppendMetadata(record, name, entries);
  ++metadata_count_;
  pipeline_->SubmitMetadata(std::move(record), name);
}

Status McapWriter::Close() {
  if (closed_) {
    return close_status_;
  }
  closed_ = true;
  if (!chunk_->empty()) {
    CloseChunk();
  }
  pipeline_->Drain();

  std::vector<std::uint64_t> counts;
  counts.reserve(channels_.size());
  for (const Channel& channel : channels_) {
    counts.push_back(channel.messages);
  }
  Bytes statistics;
  mcap_detail::AppendStatistics(
      statistics, {.message_count = messages_,
                   .schema_count = static_cast<std::uint16_t>(schema_ids_.size()),
                   .channel_count = static_cast<std::uint32_t>(channels_.size()),
                   .attachment_count = 0,
                   .metadata_count = metadata_count_,
                   .chunk_count = static_cast<std::uint32_t>(output_->chunks_written()),
                   .message_start_time_ns = message_start_time_ns_,
                   .message_end_time_ns = message_end_time_ns_,
                   .channel_message_counts = counts});
  close_status_ = output_->Finish(summary_schemas_, summary_channels_, statistics);
  return close_status_;
}

McapStats McapWriter::stats() const {
  McapStats stats;
  stats.messages = messages_;
  stats.chunks = output_->chunks_written();
  stats.bytes_written = output_->bytes_written();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    stats.messages_per_channel[static_cast<ChannelId>(i + 1)] = channels_[i].messages;
  }
  stats.refused = refused_;
  return stats;
}

}  // namespace cyclops::comms::viewer
