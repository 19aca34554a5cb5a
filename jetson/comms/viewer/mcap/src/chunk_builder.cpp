#include "chunk_builder.hpp"

#include <algorithm>

namespace cyclops::comms::viewer::mcap_detail {
namespace {

bool Earlier(const MessageIndexEntry& a, const MessageIndexEntry& b) {
  return a.log_time_ns != b.log_time_ns ? a.log_time_ns < b.log_time_ns : a.offset < b.offset;
}

}  // namespace

ChunkBuilder::ChunkBuilder(std::size_t reserve_bytes) {
  records_.reserve(reserve_bytes);
}

void ChunkBuilder::AddMessage(std::uint16_t channel_id, std::uint32_t sequence,
                              std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                              std::span<const std::uint8_t> data) {
  if (channel_id >= indexes_.size()) {
    indexes_.resize(std::size_t{channel_id} + 1);
  }
  const std::uint64_t offset = records_.size();
  const auto header =
      MessageHeader(channel_id, sequence, log_time_ns, publish_time_ns, data.size());
  records_.insert(records_.end(), header.begin(), header.end());
  records_.insert(records_.end(), data.begin(), data.end());
  indexes_[channel_id].push_back({log_time_ns, offset});
  if (message_count_ == 0) {
    start_time_ns_ = end_time_ns_ = log_time_ns;
  } else {
    start_time_ns_ = std::min(start_time_ns_, log_time_ns);
    end_time_ns_ = std::max(end_time_ns_, log_time_ns);
  }
  ++message_count_;
}

void ChunkBuilder::SortIndexes() {
  for (auto& entries : indexes_) {
    if (!std::is_sorted(entries.begin(), entries.end(), Earlier)) {
      std::sort(entries.begin(), entries.end(), Earlier);
    }
  }
}

void ChunkBuilder::Clear() {
  records_.clear();
  for (auto& entries : indexes_) {
    entries.clear();
  }
  message_count_ = 0;
  start_time_ns_ = end_time_ns_ = 0;
}

}  // namespace cyclops::comms::viewer::mcap_detail
