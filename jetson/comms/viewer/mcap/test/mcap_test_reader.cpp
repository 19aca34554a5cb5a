#include "mcap_test_reader.hpp"

#include <zstd.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace cyclops::comms::viewer::mcap_test {
namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  std::uint64_t Le(std::size_t n) {
    Need(n);
    std::uint64_t value = 0;
    for (std::size_t i = 0; i < n; ++i) {
      value |= std::uint64_t{bytes_[at_ + i]} << (8 * i);
    }
    at_ += n;
    return value;
  }
  std::uint8_t U8() { return static_cast<std::uint8_t>(Le(1)); }
  std::uint16_t U16() { return static_cast<std::uint16_t>(Le(2)); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Le(4)); }
  std::uint64_t U64() { return Le(8); }
  std::span<const std::uint8_t> Take(std::uint64_t n) {
    Need(n);
    auto part = bytes_.subspan(at_, static_cast<std::size_t>(n));
    at_ += static_cast<std::size_t>(n);
    return part;
  }
  std::string String() {
    const auto part = Take(U32());
    return {part.begin(), part.end()};
  }
  std::map<std::string, std::string> StringMap() {
    Reader entries(Take(U32()));
    std::map<std::string, std::string> map;
    while (!entries.done()) {
      std::string key = entries.String();
      map[key] = entries.String();
    }
    return map;
  }
  bool done() const { return at_ == bytes_.size(); }
  std::size_t at() const { return at_; }

 private:
  void Need(std::uint64_t n) const {
    if (n > bytes_.size() - at_) {
      throw std::runtime_error("MCAP test reader: " + std::to_string(n) + " bytes wanted at " +
                               std::to_string(at_) + ", " + std::to_string(bytes_.size() - at_) +
                               " left");
    }
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

RawRecord NextRecord(Reader& reader, std::uint64_t base) {
  RawRecord record;
  record.offset = base + reader.at();
  record.opcode = reader.U8();
  const std::uint64_t length = reader.U64();
  record.content = reader.Take(length);
  record.length = 9 + length;
  return record;
}

Schema ParseSchema(std::span<const std::uint8_t> content) {
  Reader r(content);
  Schema schema;
  schema.id = r.U16();
  schema.name = r.String();
  schema.encoding = r.String();
  schema.data = r.String();
  return schema;
}

Channel ParseChannel(std::span<const std::uint8_t> content) {
  Reader r(content);
  Channel channel;
  channel.id = r.U16();
  channel.schema_id = r.U16();
  channel.topic = r.String();
  channel.message_encoding = r.String();
  channel.metadata = r.StringMap();
  return channel;
}

Chunk ParseChunk(const RawRecord& raw) {
  Reader r(raw.content);
  Chunk chunk;
  chunk.offset = raw.offset;
  chunk.length = raw.length;
  chunk.start_ns = r.U64();
  chunk.end_ns = r.U64();
  chunk.uncompressed_size = r.U64();
  chunk.uncompressed_crc = r.U32();
  chunk.compression = r.String();
  const auto stored = r.Take(r.U64());
  chunk.stored.assign(stored.begin(), stored.end());
  if (chunk.compression == "zstd") {
    chunk.records.resize(chunk.uncompressed_size);
    const std::size_t size =
        ZSTD_decompress(chunk.records.data(), chunk.records.size(), stored.data(), stored.size());
    if (ZSTD_isError(size) != 0 || size != chunk.uncompressed_size) {
      throw std::runtime_error("MCAP test reader: chunk does not decompress to its size");
    }
  } else if (chunk.compression.empty()) {
    chunk.records = chunk.stored;
  } else {
    throw std::runtime_error("MCAP test reader: unknown compression " + chunk.compression);
  }
  Reader inner(chunk.records);
  while (!inner.done()) {
    const RawRecord record = NextRecord(inner, 0);
    chunk.inner.push_back(record);
    if (record.opcode == 0x05) {
      Reader m(record.content);
      Message message;
      message.channel_id = m.U16();
      message.sequence = m.U32();
      message.log_time_ns = m.U64();
      message.publish_time_ns = m.U64();
      const auto data = m.Take(record.content.size() - m.at());
      message.data.assign(data.begin(), data.end());
      message.offset = record.offset;
      chunk.messages.push_back(std::move(message));
    }
  }
  return chunk;
}

MessageIndex ParseMessageIndex(const RawRecord& raw) {
  Reader r(raw.content);
  MessageIndex index;
  index.offset = raw.offset;
  index.length = raw.length;
  index.channel_id = r.U16();
  Reader entries(r.Take(r.U32()));
  while (!entries.done()) {
    const std::uint64_t log_time = entries.U64();
    index.entries.emplace_back(log_time, entries.U64());
  }
  return index;
}

ChunkIndex ParseChunkIndex(std::span<const std::uint8_t> content) {
  Reader r(content);
  ChunkIndex index;
  index.start_ns = r.U64();
  index.end_ns = r.U64();
  index.chunk_start_offset = r.U64();
  index.chunk_length = r.U64();
  Reader offsets(r.Take(r.U32()));
  while (!offsets.done()) {
    const std::uint16_t channel = offsets.U16();
    index.message_index_offsets[channel] = offsets.U64();
  }
  index.message_index_length = r.U64();
  index.compression = r.String();
  index.compressed_size = r.U64();
  index.uncompressed_size = r.U64();
  return index;
}

Statistics ParseStatistics(std::span<const std::uint8_t> content) {
  Reader r(content);
  Statistics s;
  s.message_count = r.U64();
  s.schema_count = r.U16();
  s.channel_count = r.U32();
  s.attachment_count = r.U32();
  s.metadata_count = r.U32();
  s.chunk_count = r.U32();
  s.start_ns = r.U64();
  s.end_ns = r.U64();
  Reader counts(r.Take(r.U32()));
  while (!counts.done()) {
    const std::uint16_t channel = counts.U16();
    s.channel_message_counts[channel] = counts.U64();
  }
  return s;
}

}  // namespace

Bytes ReadFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error("cannot open " + path);
  }
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint32_t ReferenceCrc32(std::span<const std::uint8_t> bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const std::uint8_t byte : bytes) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 1u) != 0 ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
    }
  }
  return ~crc;
}

McapFile ParseMcap(std::span<const std::uint8_t> file) {
  if (file.size() < 16 || !std::equal(std::begin(kMagic), std::end(kMagic), file.begin()) ||
      !std::equal(std::begin(kMagic), std::end(kMagic), file.end() - 8)) {
    throw std::runtime_error("MCAP test reader: no magic at both ends");
  }
  McapFile mcap;
  Reader reader(file.subspan(8, file.size() - 16));
  bool in_summary = false;
  bool footer_seen = false;
  while (!reader.done()) {
    if (footer_seen) {
      throw std::runtime_error("MCAP test reader: records after the footer");
    }
    const RawRecord raw = NextRecord(reader, 8);
    mcap.records.push_back(raw);
    Reader r(raw.content);
    switch (raw.opcode) {
      case 0x01:
        mcap.profile = r.String();
        mcap.library = r.String();
        break;
      case 0x02:
        mcap.summary_start = r.U64();
        mcap.summary_offset_start = r.U64();
        mcap.summary_crc = r.U32();
        footer_seen = true;
        break;
      case 0x03:
        (in_summary ? mcap.summary_schemas : mcap.schemas).push_back(ParseSchema(raw.content));
        break;
      case 0x04:
        (in_summary ? mcap.summary_channels : mcap.channels).push_back(ParseChannel(raw.content));
        break;
      case 0x06:
        mcap.chunks.push_back(ParseChunk(raw));
        break;
      case 0x07:
        mcap.message_indexes.push_back(ParseMessageIndex(raw));
        break;
      case 0x08:
        mcap.chunk_indexes.push_back(ParseChunkIndex(raw.content));
        break;
      case 0x0B:
        mcap.statistics.push_back(ParseStatistics(raw.content));
        break;
      case 0x0C: {
        Metadata metadata;
        metadata.offset = raw.offset;
        metadata.length = raw.length;
        metadata.name = r.String();
        metadata.entries = r.StringMap();
        mcap.metadata.push_back(std::move(metadata));
        break;
      }
      case 0x0D: {
        MetadataIndex index;
        index.offset = r.U64();
        index.length = r.U64();
        index.name = r.String();
        mcap.metadata_indexes.push_back(std::move(index));
        break;
      }
      case 0x0E: {
        SummaryOffset offset;
        offset.group_opcode = r.U8();
        offset.start = r.U64();
        offset.length = r.U64();
        mcap.summary_offsets.push_back(offset);
        break;
      }
      case 0x0F:
        mcap.data_end_offset = raw.offset;
        mcap.data_section_crc = r.U32();
        in_summary = true;
        break;
      default:
        throw std::runtime_error("MCAP test reader: unexpected opcode " +
                                 std::to_string(raw.opcode));
    }
  }
  if (!footer_seen) {
    throw std::runtime_error("MCAP test reader: no footer");
  }
  return mcap;
}

}  // namespace cyclops::comms::viewer::mcap_test
