#pragma once

// MCAP's records (https://mcap.dev/spec) as bytes: little-endian integers, strings and maps
// with length prefixes, each record an opcode and its content length before its fields.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace cyclops::comms::viewer::mcap_detail {

using Bytes = std::vector<std::uint8_t>;

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
// Opcode and content length.
inline constexpr std::size_t kRecordPrefixBytes = 1 + 8;
// A Message record up to its data: prefix, channel id, sequence, log time, publish time.
inline constexpr std::size_t kMessageHeaderBytes = kRecordPrefixBytes + 2 + 4 + 8 + 8;

void PutU8(Bytes& out, std::uint8_t value);
void PutU16(Bytes& out, std::uint16_t value);
void PutU32(Bytes& out, std::uint32_t value);
void PutU64(Bytes& out, std::uint64_t value);
void PutString(Bytes& out, std::string_view text);  // uint32 length, then the bytes
void PutStringMap(Bytes& out, const std::map<std::string, std::string>& entries);

// Starts a record: its opcode and a length that EndRecord fills in. Returns where it starts.
std::size_t BeginRecord(Bytes& out, Opcode opcode);
void EndRecord(Bytes& out, std::size_t record_start);

// The fixed part of a Message record whose data is `data_bytes` long; the data follows it.
std::array<std::uint8_t, kMessageHeaderBytes> MessageHeader(std::uint16_t channel_id,
                                                            std::uint32_t sequence,
                                                            std::uint64_t log_time_ns,
                                                            std::uint64_t publish_time_ns,
                                                            std::size_t data_bytes);

void AppendHeader(Bytes& out, std::string_view profile, std::string_view library);
void AppendSchema(Bytes& out, std::uint16_t id, std::string_view name, std::string_view encoding,
                  std::string_view data);
void AppendChannel(Bytes& out, std::uint16_t id, std::uint16_t schema_id, std::string_view topic,
                   std::string_view message_encoding,
                   const std::map<std::string, std::string>& metadata);
void AppendMetadata(Bytes& out, std::string_view name,
                    const std::map<std::string, std::string>& entries);
void AppendMetadataIndex(Bytes& out, std::uint64_t offset, std::uint64_t length,
                         std::string_view name);
void AppendSummaryOffset(Bytes& out, Opcode group, std::uint64_t start, std::uint64_t length);
void AppendDataEnd(Bytes& out, std::uint32_t data_section_crc);

struct ChunkHeader {
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string_view compression;    // "" or "zstd"
  std::uint64_t records_size = 0;  // the stored (compressed) records that follow
};
// A Chunk record up to its records, which follow it.
void AppendChunkHeader(Bytes& out, const ChunkHeader& chunk);

struct ChunkIndexEntry {
  std::uint16_t channel_id;
  std::uint64_t message_index_offset;
};
struct ChunkIndex {
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;
  std::span<const ChunkIndexEntry> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string_view compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};
void AppendChunkIndex(Bytes& out, const ChunkIndex& index);

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  // Channel id i + 1's message count at i.
  std::span<const std::uint64_t> channel_message_counts;
};
void AppendStatistics(Bytes& out, const Statistics& statistics);

}  // namespace cyclops::comms::viewer::mcap_detail
