#pragma once

// The file itself: everything that knows byte offsets in it. Writes top-level records, chunks
// (compressed, with their message indexes) and the closing summary, keeps the chunk and
// metadata indexes the summary needs, the data section's CRC, and the first I/O error. Used by
// one thread at a time (the worker while it runs); its counters may be read from any.

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "chunk_builder.hpp"
#include "cyclops/common/status.hpp"
#include "mcap_records.hpp"

struct ZSTD_CCtx_s;

namespace cyclops::comms::viewer::mcap_detail {

class McapOutput {
 public:
  // Creates `path` and writes the magic and Header. zstd_level 0 stores chunks uncompressed.
  static Result<std::unique_ptr<McapOutput>> Open(const std::string& path, int zstd_level,
                                                  std::string_view profile,
                                                  std::string_view library);
  ~McapOutput();
  McapOutput(const McapOutput&) = delete;
  McapOutput& operator=(const McapOutput&) = delete;

  // Records outside chunks (Schema, Channel), as they are.
  void WriteRecords(std::span<const std::uint8_t> records);
  // A Metadata record, remembered for the summary's Metadata Index.
  void WriteMetadata(std::span<const std::uint8_t> record, std::string_view name);
  // The chunk, then one Message Index record per channel in it; remembered for the summary's
  // Chunk Index. Sorts the chunk's indexes.
  void WriteChunk(ChunkBuilder& chunk);
  // DataEnd, the summary (the given Schema, Channel and Statistics records, then the chunk and
  // metadata indexes), Summary Offsets, Footer and magic; closes the file. Returns the first
  // error of the whole write.
  Status Finish(std::span<const std::uint8_t> schemas, std::span<const std::uint8_t> channels,
                std::span<const std::uint8_t> statistics);

  std::uint64_t bytes_written() const { return bytes_written_.load(std::memory_order_relaxed); }
  std::uint64_t chunks_written() const { return chunks_written_.load(std::memory_order_relaxed); }

 private:
  McapOutput(std::FILE* file, std::string path, int zstd_level, ZSTD_CCtx_s* zstd);
  void Emit(std::span<const std::uint8_t> bytes);
  void Fail(const char* what, int error_number);

  std::FILE* file_;
  std::string path_;
  int zstd_level_;
  ZSTD_CCtx_s* zstd_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;  // CRC-32 of everything written so far, as zlib chains it
  Status error_;
  Bytes compressed_;  // reused by every chunk
  Bytes scratch_;     // a chunk's header, then its message indexes
  std::vector<ChunkIndexEntry> index_offsets_;
  Bytes chunk_indexes_;     // Chunk Index records, for the summary
  Bytes metadata_indexes_;  // Metadata Index records, for the summary
  std::atomic<std::uint64_t> bytes_written_{0};
  std::atomic<std::uint64_t> chunks_written_{0};
};

}  // namespace cyclops::comms::viewer::mcap_detail
