#include "mcap_output.hpp"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace cyclops::comms::viewer::mcap_detail {
namespace {

constexpr std::string_view kZstd = "zstd";

StatusCode CodeForOpenError(int error_number) {
  switch (error_number) {
    case ENOENT:
    case ENOTDIR:
      return StatusCode::kNotFound;
    case EACCES:
    case EPERM:
    case EROFS:
      return StatusCode::kPermissionDenied;
    default:
      return StatusCode::kUnavailable;
  }
}

// zlib's CRC-32 (the one MCAP specifies), about four times the speed of proto/framing's
// slicing-by-4: the worker runs it over every chunk's records and again over every byte it
// writes (the data section's CRC), which made it the worker's largest cost.
std::uint32_t Crc32(std::uint32_t crc, std::span<const std::uint8_t> bytes) {
  constexpr std::size_t kMaxStep = std::size_t{1} << 30;  // zlib takes a 32-bit length
  while (!bytes.empty()) {
    const std::size_t step = std::min(bytes.size(), kMaxStep);
    crc = static_cast<std::uint32_t>(crc32(crc, bytes.data(), static_cast<unsigned>(step)));
    bytes = bytes.subspan(step);
  }
  return crc;
}

}  // namespace

Result<std::unique_ptr<McapOutput>> McapOutput::Open(const std::string& path, int zstd_level,
                                                     std::string_view profile,
                                                     std::string_view library) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) {
    const int error_number = errno;
    return Status(CodeForOpenError(error_number),
                  "cannot create MCAP file '" + path + "': " + std::strerror(error_number));
  }
  ZSTD_CCtx* zstd = nullptr;
  if (zstd_level > 0) {
    zstd = ZSTD_createCCtx();
    if (zstd == nullptr) {
      std::fclose(file);
      return Status(StatusCode::kInternal, "cannot create a zstd compression context");
    }
  }
  std::unique_ptr<McapOutput> output(new McapOutput(file, path, zstd_level, zstd));
  Bytes start(kMagic.begin(), kMagic.end());
  AppendHeader(start, profile, library);
  output->Emit(start);
  return output;
}

McapOutput::McapOutput(std::FILE* file, std::string path, int zstd_level, ZSTD_CCtx_s* zstd)
    : file_(file), path_(std::move(path)), zstd_level_(zstd_level), zstd_(zstd) {}

McapOutput::~McapOutput() {
  if (file_ != nullptr) {
    std::fclose(file_);
  }
  ZSTD_freeCCtx(zstd_);
}

void McapOutput::Fail(const char* what, int error_number) {
  if (error_.ok()) {
    error_ = Status(StatusCode::kDataLoss, std::string(what) + " MCAP file '" + path_ +
                                               "': " + std::strerror(error_number));
  }
}

void McapOutput::Emit(std::span<const std::uint8_t> bytes) {
  // After an error the offsets no longer match the file: nothing more is worth writing.
  if (!error_.ok() || file_ == nullptr || bytes.empty()) {
    return;
  }
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    Fail("cannot write", errno);
    return;
  }
  data_crc_ = Crc32(data_crc_, bytes);
  offset_ += bytes.size();
  bytes_written_.store(offset_, std::memory_order_relaxed);
}

void McapOutput::WriteRecords(std::span<const std::uint8_t> records) {
  Emit(records);
}

void McapOutput::WriteMetadata(std::span<const std::uint8_t> record, std::string_view name) {
  AppendMetadataIndex(metadata_indexes_, offset_, record.size(), name);
  Emit(record);
}

void McapOutput::WriteChunk(ChunkBuilder& chunk) {
  chunk.SortIndexes();
  const std::span<const std::uint8_t> records = chunk.records();
  std::span<const std::uint8_t> stored = records;
  std::string_view compression;
  if (zstd_ != nullptr) {
    const std::size_t bound = ZSTD_compressBound(records.size());
    if (compressed_.size() < bound) {
      compressed_.resize(bound);
    }
    const std::size_t size = ZSTD_compressCCtx(zstd_, compressed_.data(), compressed_.size(),
                                               records.data(), records.size(), zstd_level_);
    // Should zstd ever refuse, the chunk is stored as it is: still a valid file.
    if (ZSTD_isError(size) == 0) {
      stored = std::span<const std::uint8_t>(compressed_).first(size);
      compression = kZstd;
    }
  }

  const std::uint64_t chunk_start = offset_;
  scratch_.clear();
  AppendChunkHeader(scratch_, {.message_start_time_ns = chunk.message_start_time_ns(),
                               .message_end_time_ns = chunk.message_end_time_ns(),
                               .uncompressed_size = records.size(),
                               .uncompressed_crc = Crc32(0, records),
                               .compression = compression,
                               .records_size = stored.size()});
  const std::uint64_t chunk_length = scratch_.size() + stored.size();
  Emit(scratch_);
  Emit(stored);

  const std::uint64_t indexes_start = offset_;
  scratch_.clear();
  index_offsets_.clear();
  const auto& indexes = chunk.indexes();
  for (std::size_t channel = 1; channel < indexes.size(); ++channel) {
    if (indexes[channel].empty()) {
      continue;
    }
    const auto channel_id = static_cast<std::uint16_t>(channel);
    index_offsets_.push_back({channel_id, indexes_start + scratch_.size()});
    const std::size_t record_start = BeginRecord(scratch_, Opcode::kMessageIndex);
    PutU16(scratch_, channel_id);
    PutU32(scratch_, static_cast<std::uint32_t>(indexes[channel].size() * 16));
    for (const MessageIndexEntry& entry : indexes[channel]) {
      PutU64(scratch_, entry.log_time_ns);
      PutU64(scratch_, entry.offset);
    }
    EndRecord(scratch_, record_start);
  }
  Emit(scratch_);

  AppendChunkIndex(chunk_indexes_, {.message_start_time_ns = chunk.message_start_time_ns(),
                                    .message_end_time_ns = chunk.message_end_time_ns(),
                                    .chunk_start_offset = chunk_start,
                                    .chunk_length = chunk_length,
                                    .message_index_offsets = index_offsets_,
                                    .message_index_length = scratch_.size(),
                                    .compression = compression,
                                    .compressed_size = stored.size(),
                                    .uncompressed_size = records.size()});
  chunks_written_.fetch_add(1, std::memory_order_relaxed);
}

Status McapOutput::Finish(std::span<const std::uint8_t> schemas,
                          std::span<const std::uint8_t> channels,
                          std::span<const std::uint8_t> statistics) {
  if (file_ == nullptr) {
    return error_;
  }
  Bytes tail;
  AppendDataEnd(tail, data_crc_);
  Emit(tail);

  // The summary: one group per record kind, each found again through a Summary Offset.
  const std::uint64_t summary_start = offset_;
  tail.clear();
  Bytes offsets;
  const auto group = [&](Opcode opcode, std::span<const std::uint8_t> records) {
    if (records.empty()) {
      return;
    }
    AppendSummaryOffset(offsets, opcode, summary_start + tail.size(), records.size());
    tail.insert(tail.end(), records.begin(), records.end());
  };
  group(Opcode::kSchema, schemas);
  group(Opcode::kChannel, channels);
  group(Opcode::kStatistics, statistics);
  group(Opcode::kChunkIndex, chunk_indexes_);
  group(Opcode::kMetadataIndex, metadata_indexes_);
  const std::uint64_t summary_offset_start = summary_start + tail.size();
  tail.insert(tail.end(), offsets.begin(), offsets.end());

  // The Footer's CRC covers the summary through its own summary_offset_start field.
  PutU8(tail, static_cast<std::uint8_t>(Opcode::kFooter));
  PutU64(tail, 8 + 8 + 4);
  PutU64(tail, summary_start);
  PutU64(tail, summary_offset_start);
  PutU32(tail, Crc32(0, tail));
  tail.insert(tail.end(), kMagic.begin(), kMagic.end());
  Emit(tail);

  if (std::fflush(file_) != 0) {
    Fail("cannot write", errno);
  }
  const int closed = std::fclose(file_);
  const int close_errno = errno;
  file_ = nullptr;
  if (closed != 0) {
    Fail("cannot close", close_errno);
  }
  return error_;
}

}  // namespace cyclops::comms::viewer::mcap_detail
