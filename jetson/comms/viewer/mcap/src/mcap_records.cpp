#include "mcap_records.hpp"

namespace cyclops::comms::viewer::mcap_detail {
namespace {

template <class T>
void PutLe(Bytes& out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
  }
}

template <class T>
void StoreLe(std::uint8_t* at, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    at[i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
}

// Maps and arrays carry their byte length before their entries: a placeholder, filled once the
// entries are written.
std::size_t BeginLengthU32(Bytes& out) {
  const std::size_t at = out.size();
  PutU32(out, 0);
  return at;
}

void EndLengthU32(Bytes& out, std::size_t at) {
  StoreLe(out.data() + at, static_cast<std::uint32_t>(out.size() - at - 4));
}

}  // namespace

void PutU8(Bytes& out, std::uint8_t value) {
  out.push_back(value);
}
void PutU16(Bytes& out, std::uint16_t value) {
  PutLe(out, value);
}
void PutU32(Bytes& out, std::uint32_t value) {
  PutLe(out, value);
}
void PutU64(Bytes& out, std::uint64_t value) {
  PutLe(out, value);
}

void PutString(Bytes& out, std::string_view text) {
  PutU32(out, static_cast<std::uint32_t>(text.size()));
  out.insert(out.end(), text.begin(), text.end());
}

void PutStringMap(Bytes& out, const std::map<std::string, std::string>& entries) {
  const std::size_t length_at = BeginLengthU32(out);
  for (const auto& [key, value] : entries) {
    PutString(out, key);
    PutString(out, value);
  }
  EndLengthU32(out, length_at);
}

std::size_t BeginRecord(Bytes& out, Opcode opcode) {
  const std::size_t start = out.size();
  PutU8(out, static_cast<std::uint8_t>(opcode));
  PutU64(out, 0);
  return start;
}

void EndRecord(Bytes& out, std::size_t record_start) {
  StoreLe(out.data() + record_start + 1,
          static_cast<std::uint64_t>(out.size() - record_start - kRecordPrefixBytes));
}

std::array<std::uint8_t, kMessageHeaderBytes> MessageHeader(std::uint16_t channel_id,
                                                            std::uint32_t sequence,
                                                            std::uint64_t log_time_ns,
                                                            std::uint64_t publish_time_ns,
                                                            std::size_t data_bytes) {
  std::array<std::uint8_t, kMessageHeaderBytes> header{};
  std::uint8_t* p = header.data();
  p[0] = static_cast<std::uint8_t>(Opcode::kMessage);
  StoreLe(p + 1, static_cast<std::uint64_t>(kMessageHeaderBytes - kRecordPrefixBytes + data_bytes));
  StoreLe(p + 9, channel_id);
  StoreLe(p + 11, sequence);
  StoreLe(p + 15, log_time_ns);
  StoreLe(p + 23, publish_time_ns);
  return header;
}

void AppendHeader(Bytes& out, std::string_view profile, std::string_view library) {
  const std::size_t start = BeginRecord(out, Opcode::kHeader);
  PutString(out, profile);
  PutString(out, library);
  EndRecord(out, start);
}

void AppendSchema(Bytes& out, std::uint16_t id, std::string_view name, std::string_view encoding,
                  std::string_view data) {
  const std::size_t start = BeginRecord(out, Opcode::kSchema);
  PutU16(out, id);
  PutString(out, name);
  PutString(out, encoding);
  PutString(out, data);  // the schema's bytes: uint32 length, as a string's
  EndRecord(out, start);
}

void AppendChannel(Bytes& out, std::uint16_t id, std::uint16_t schema_id, std::string_view topic,
                   std::string_view message_encoding,
                   const std::map<std::string, std::string>& metadata) {
  const std::size_t start = BeginRecord(out, Opcode::kChannel);
  PutU16(out, id);
  PutU16(out, schema_id);
  PutString(out, topic);
  PutString(out, message_encoding);
  PutStringMap(out, metadata);
  EndRecord(out, start);
}

void AppendMetadata(Bytes& out, std::string_view name,
                    const std::map<std::string, std::string>& entries) {
  const std::size_t start = BeginRecord(out, Opcode::kMetadata);
  PutString(out, name);
  PutStringMap(out, entries);
  EndRecord(out, start);
}

void AppendMetadataIndex(Bytes& out, std::uint64_t offset, std::uint64_t length,
                         std::string_view name) {
  const std::size_t start = BeginRecord(out, Opcode::kMetadataIndex);
  PutU64(out, offset);
  PutU64(out, length);
  PutString(out, name);
  EndRecord(out, start);
}

void AppendSummaryOffset(Bytes& out, Opcode group, std::uint64_t group_start,
                         std::uint64_t group_length) {
  const std::size_t start = BeginRecord(out, Opcode::kSummaryOffset);
  PutU8(out, static_cast<std::uint8_t>(group));
  PutU64(out, group_start);
  PutU64(out, group_length);
  EndRecord(out, start);
}

void AppendDataEnd(Bytes& out, std::uint32_t data_section_crc) {
  const std::size_t start = BeginRecord(out, Opcode::kDataEnd);
  PutU32(out, data_section_crc);
  EndRecord(out, start);
}

void AppendChunkHeader(Bytes& out, const ChunkHeader& chunk) {
  PutU8(out, static_cast<std::uint8_t>(Opcode::kChunk));
  PutU64(out, 8 + 8 + 8 + 4 + 4 + chunk.compression.size() + 8 + chunk.records_size);
  PutU64(out, chunk.message_start_time_ns);
  PutU64(out, chunk.message_end_time_ns);
  PutU64(out, chunk.uncompressed_size);
  PutU32(out, chunk.uncompressed_crc);
  PutString(out, chunk.compression);
  PutU64(out, chunk.records_size);
}

void AppendChunkIndex(Bytes& out, const ChunkIndex& index) {
  const std::size_t start = BeginRecord(out, Opcode::kChunkIndex);
  PutU64(out, index.message_start_time_ns);
  PutU64(out, index.message_end_time_ns);
  PutU64(out, index.chunk_start_offset);
  PutU64(out, index.chunk_length);
  const std::size_t length_at = BeginLengthU32(out);
  for (const ChunkIndexEntry& entry : index.message_index_offsets) {
    PutU16(out, entry.channel_id);
    PutU64(out, entry.message_index_offset);
  }
  EndLengthU32(out, length_at);
  PutU64(out, index.message_index_length);
  PutString(out, index.compression);
  PutU64(out, index.compressed_size);
  PutU64(out, index.uncompressed_size);
  EndRecord(out, start);
}

void AppendStatistics(Bytes& out, const Statistics& statistics) {
  const std::size_t start = BeginRecord(out, Opcode::kStatistics);
  PutU64(out, statistics.message_count);
  PutU16(out, statistics.schema_count);
  PutU32(out, statistics.channel_count);
  PutU32(out, statistics.attachment_count);
  PutU32(out, statistics.metadata_count);
  PutU32(out, statistics.chunk_count);
  PutU64(out, statistics.message_start_time_ns);
  PutU64(out, statistics.message_end_time_ns);
  const std::size_t length_at = BeginLengthU32(out);
  for (std::size_t i = 0; i < statistics.channel_message_counts.size(); ++i) {
    PutU16(out, static_cast<std::uint16_t>(i + 1));
    PutU64(out, statistics.channel_message_counts[i]);
  }
  EndLengthU32(out, length_at);
  EndRecord(out, start);
}

}  // namespace cyclops::comms::viewer::mcap_detail
