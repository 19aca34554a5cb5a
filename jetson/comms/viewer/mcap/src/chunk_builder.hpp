#pragma once

// The open chunk: Message records appended to one buffer, and per channel the (log time,
// offset) pairs its Message Index records will carry. Cleared, not freed, when written, so that
// a chunk reused from the pool costs no allocation per message.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mcap_records.hpp"

namespace cyclops::comms::viewer::mcap_detail {

struct MessageIndexEntry {
  std::uint64_t log_time_ns;
  std::uint64_t offset;  // of the Message record in the uncompressed records
};

class ChunkBuilder {
 public:
  explicit ChunkBuilder(std::size_t reserve_bytes);

  void AddMessage(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                  std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);
  // Puts each channel's entries in log time order (ties by offset), for readers that bisect
  // them; messages themselves stay in the order they came.
  void SortIndexes();
  void Clear();

  bool empty() const { return message_count_ == 0; }
  std::size_t size_bytes() const { return records_.size(); }
  std::span<const std::uint8_t> records() const { return records_; }
  std::uint64_t message_start_time_ns() const { return start_time_ns_; }
  std::uint64_t message_end_time_ns() const { return end_time_ns_; }
  // Channel id i's entries at i (0, no channel, stays empty).
  const std::vector<std::vector<MessageIndexEntry>>& indexes() const { return indexes_; }

 private:
  Bytes records_;
  std::vector<std::vector<MessageIndexEntry>> indexes_;
  std::uint64_t message_count_ = 0;
  std::uint64_t start_time_ns_ = 0;
  std::uint64_t end_time_ns_ = 0;
};

}  // namespace cyclops::comms::viewer::mcap_detail
