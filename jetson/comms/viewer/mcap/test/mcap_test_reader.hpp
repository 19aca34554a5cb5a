#pragma once

// A small MCAP decoder of the test's own, written from the specification and sharing nothing
// with the writer: it splits a file into its records and decodes those the writer makes, so
// that the tests check the bytes, not the writer's idea of them. Malformed input throws.

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace cyclops::comms::viewer::mcap_test {

using Bytes = std::vector<std::uint8_t>;

struct RawRecord {
  std::uint8_t opcode = 0;
  std::uint64_t offset = 0;  // of the opcode, in the file (or in the chunk's records)
  std::uint64_t length = 0;  // the whole record: opcode, length and content
  std::span<const std::uint8_t> content;
};

struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};
struct Channel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::string data;
  std::uint64_t offset = 0;  // in the chunk's uncompressed records
};
struct Chunk {
  std::uint64_t offset = 0, length = 0;
  std::uint64_t start_ns = 0, end_ns = 0, uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
  Bytes stored;                  // the records as stored
  Bytes records;                 // decompressed
  std::vector<RawRecord> inner;  // over `records`
  std::vector<Message> messages;
};
struct MessageIndex {
  std::uint64_t offset = 0, length = 0;
  std::uint16_t channel_id = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> entries;  // (log time, offset)
};
struct ChunkIndex {
  std::uint64_t start_ns = 0, end_ns = 0, chunk_start_offset = 0, chunk_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
};
struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t start_ns = 0, end_ns = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};
struct Metadata {
  std::uint64_t offset = 0, length = 0;
  std::string name;
  std::map<std::string, std::string> entries;
};
struct MetadataIndex {
  std::uint64_t offset = 0, length = 0;
  std::string name;
};
struct SummaryOffset {
  std::uint8_t group_opcode = 0;
  std::uint64_t start = 0, length = 0;
};

struct McapFile {
  std::string profile, library;
  std::vector<RawRecord> records;  // every top-level record, header to footer
  // Data section
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<Chunk> chunks;
  std::vector<MessageIndex> message_indexes;
  std::vector<Metadata> metadata;
  std::uint64_t data_end_offset = 0;
  std::uint32_t data_section_crc = 0;
  // Summary section
  std::vector<Schema> summary_schemas;
  std::vector<Channel> summary_channels;
  std::vector<Statistics> statistics;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<MetadataIndex> metadata_indexes;
  std::vector<SummaryOffset> summary_offsets;
  // Footer
  std::uint64_t summary_start = 0, summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};

Bytes ReadFileBytes(const std::string& path);
McapFile ParseMcap(std::span<const std::uint8_t> file);
// CRC-32 (ISO-HDLC), bit by bit: slow and obviously the specification's.
std::uint32_t ReferenceCrc32(std::span<const std::uint8_t> bytes);

}  // namespace cyclops::comms::viewer::mcap_test
