#include "cyclops/comms/viewer/mcap_writer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "mcap_test_reader.hpp"

namespace cyclops::comms::viewer {
namespace {

using mcap_test::McapFile;
using mcap_test::ParseMcap;
using mcap_test::RawRecord;
using mcap_test::ReadFileBytes;
using mcap_test::ReferenceCrc32;

constexpr char kPoseSchema[] =
    R"({"type":"object","properties":{"x":{"type":"number"}},"required":["x"]})";
constexpr char kTextSchema[] =
    R"({"type":"object","properties":{"text":{"type":"string"}},"required":["text"]})";

std::span<const std::uint8_t> AsBytes(const std::string& text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("mcap_writer_test_" + std::to_string(getpid()) + "_" + name + ".mcap"))
      .string();
}

McapOptions Options(std::size_t chunk_size_bytes, int zstd_level = 1) {
  McapOptions options;
  options.chunk_size_bytes = chunk_size_bytes;
  options.zstd_level = zstd_level;
  return options;
}

ChannelSpec Spec(std::string topic, std::string schema_name, std::string schema) {
  ChannelSpec spec;
  spec.topic = std::move(topic);
  spec.schema_name = std::move(schema_name);
  spec.schema = std::move(schema);
  return spec;
}

const RawRecord* RecordAt(const McapFile& file, std::uint64_t offset) {
  for (const RawRecord& record : file.records) {
    if (record.offset == offset) {
      return &record;
    }
  }
  return nullptr;
}

struct WrittenMessage {
  ChannelId channel;
  std::uint64_t log_time_ns;
  std::uint64_t publish_time_ns;
  std::string data;
};

// background compression, zstd level
class McapWriterFile : public ::testing::TestWithParam<std::tuple<bool, int>> {
 protected:
  void SetUp() override {
    path_ = TempPath("file_" + std::to_string(std::get<0>(GetParam())) + "_" +
                     std::to_string(std::get<1>(GetParam())));
    McapOptions options = Options(4096);
    options.profile = "cyclops-test";
    options.compress_in_background = std::get<0>(GetParam());
    options.zstd_level = std::get<1>(GetParam());
    auto opened = McapWriter::Open(path_, options);
    ASSERT_TRUE(opened.ok()) << opened.status().message();
    McapWriter& writer = **opened;

    channels_.push_back(writer.AddChannel(Spec("/a", "cyclops.Pose", kPoseSchema)));
    channels_.push_back(writer.AddChannel(Spec("/b", "cyclops.Pose", kPoseSchema)));
    channels_.push_back(writer.AddChannel(Spec("/c", "cyclops.Text", kTextSchema)));
    channels_.push_back(writer.AddChannel(Spec("/d", "", "")));
    writer.AddMetadata("scenario", {{"name", "paper1"}, {"seed", "7"}});
    for (int i = 0; i < 600; ++i) {
      // Up to 2 ms early or late: a chunk's messages are not in time order.
      const auto log_time =
          static_cast<std::uint64_t>(10'000'000 + 1'000'000 * i + ((i * 7919) % 5 - 2) * 400'000);
      const ChannelId channel = channels_[static_cast<std::size_t>(i) % channels_.size()];
      std::string data = R"({"x":)" + std::to_string(i) + R"(,"text":")" +
                         std::string(static_cast<std::size_t>(i % 50), 'k') + R"("})";
      writer.Write(channel, static_cast<std::int64_t>(log_time),
                   static_cast<std::int64_t>(log_time + 5), AsBytes(data));
      written_.push_back({channel, log_time, log_time + 5, std::move(data)});
      if (i == 300) {
        writer.AddMetadata("midway", {});
      }
    }
    // A channel added after its schema's others, with a same-named schema of other text.
    channels_.push_back(writer.AddChannel(Spec("/e", "cyclops.Pose", kTextSchema)));
    const Status closed = writer.Close();
    ASSERT_TRUE(closed.ok()) << closed.message();
    stats_ = writer.stats();
    bytes_ = ReadFileBytes(path_);
    ASSERT_NO_THROW(file_ = ParseMcap(bytes_));
  }
  void TearDown() override { std::filesystem::remove(path_); }

  std::string path_;
  std::vector<ChannelId> channels_;
  std::vector<WrittenMessage> written_;
  McapStats stats_;
  mcap_test::Bytes bytes_;
  McapFile file_;
};

TEST_P(McapWriterFile, HeaderAndFooterFrameTheFile) {
  EXPECT_EQ(file_.profile, "cyclops-test");
  EXPECT_EQ(file_.library, "cyclops");
  ASSERT_FALSE(file_.records.empty());
  EXPECT_EQ(file_.records.front().opcode, 0x01);
  EXPECT_EQ(file_.records.back().opcode, 0x02);
  EXPECT_EQ(stats_.bytes_written, bytes_.size());
}

TEST_P(McapWriterFile, FooterPointsAtTheSummaryAndItsOffsets) {
  // The summary starts right after DataEnd, with a record; the summary offsets follow it.
  const RawRecord* data_end = RecordAt(file_, file_.data_end_offset);
  ASSERT_NE(data_end, nullptr);
  EXPECT_EQ(file_.summary_start, data_end->offset + data_end->length);
  const RawRecord* first_summary = RecordAt(file_, file_.summary_start);
  ASSERT_NE(first_summary, nullptr);
  EXPECT_EQ(first_summary->opcode, 0x03);
  const RawRecord* first_offset = RecordAt(file_, file_.summary_offset_start);
  ASSERT_NE(first_offset, nullptr);
  EXPECT_EQ(first_offset->opcode, 0x0E);

  // Each Summary Offset covers exactly its group's records.
  std::vector<std::uint8_t> groups;
  for (const auto& offset : file_.summary_offsets) {
    groups.push_back(offset.group_opcode);
    std::uint64_t covered = 0;
    for (const RawRecord& record : file_.records) {
      if (record.offset >= offset.start && record.offset < offset.start + offset.length) {
        EXPECT_EQ(record.opcode, offset.group_opcode);
        covered += record.length;
      }
    }
    EXPECT_EQ(covered, offset.length) << "group " << int{offset.group_opcode};
  }
  EXPECT_EQ(groups, (std::vector<std::uint8_t>{0x03, 0x04, 0x0B, 0x08, 0x0D}));
}

TEST_P(McapWriterFile, CrcsMatchTheBytes) {
  EXPECT_EQ(file_.data_section_crc, ReferenceCrc32(std::span(bytes_).first(file_.data_end_offset)));
  // The summary CRC runs through the Footer's summary_offset_start field.
  const std::uint64_t footer = file_.records.back().offset;
  EXPECT_EQ(file_.summary_crc,
            ReferenceCrc32(std::span(bytes_).subspan(
                file_.summary_start, footer + 1 + 8 + 8 + 8 - file_.summary_start)));
  for (const auto& chunk : file_.chunks) {
    EXPECT_EQ(chunk.uncompressed_crc, ReferenceCrc32(chunk.records));
    EXPECT_EQ(chunk.uncompressed_size, chunk.records.size());
  }
}

TEST_P(McapWriterFile, SchemasAreDeduplicatedAndRepeatedInTheSummary) {
  ASSERT_EQ(file_.schemas.size(), 3u);  // Pose, Text, and Pose with Text's text
  EXPECT_EQ(file_.schemas[0].name, "cyclops.Pose");
  EXPECT_EQ(file_.schemas[0].encoding, "jsonschema");
  EXPECT_EQ(file_.schemas[0].data, kPoseSchema);
  EXPECT_EQ(file_.schemas[2].name, "cyclops.Pose");
  EXPECT_EQ(file_.schemas[2].data, kTextSchema);
  ASSERT_EQ(file_.channels.size(), 5u);
  EXPECT_EQ(file_.channels[0].schema_id, file_.channels[1].schema_id);
  EXPECT_NE(file_.channels[0].schema_id, file_.channels[2].schema_id);
  EXPECT_EQ(file_.channels[3].schema_id, 0);  // no schema
  EXPECT_EQ(file_.channels[4].schema_id, file_.schemas[2].id);
  EXPECT_EQ(file_.channels[0].topic, "/a");
  EXPECT_EQ(file_.channels[0].message_encoding, "json");
  EXPECT_TRUE(file_.channels[0].metadata.empty());
  ASSERT_EQ(file_.summary_schemas.size(), file_.schemas.size());
  ASSERT_EQ(file_.summary_channels.size(), file_.channels.size());
  for (std::size_t i = 0; i < file_.channels.size(); ++i) {
    EXPECT_EQ(file_.summary_channels[i].topic, file_.channels[i].topic);
    EXPECT_EQ(file_.summary_channels[i].id, channels_[i]);
  }
}

TEST_P(McapWriterFile, ChannelsComeBeforeTheChunksThatUseThem) {
  std::map<std::uint16_t, std::uint64_t> channel_offset;
  std::map<std::uint16_t, std::uint64_t> schema_offset;
  for (const RawRecord& record : file_.records) {
    if (record.offset < file_.data_end_offset && (record.opcode == 0x03 || record.opcode == 0x04)) {
      const auto id = static_cast<std::uint16_t>(record.content[0] | record.content[1] << 8);
      (record.opcode == 0x03 ? schema_offset : channel_offset)[id] = record.offset;
    }
  }
  for (const auto& channel : file_.channels) {
    if (channel.schema_id != 0) {
      EXPECT_LT(schema_offset.at(channel.schema_id), channel_offset.at(channel.id));
    }
  }
  for (const auto& chunk : file_.chunks) {
    for (const auto& message : chunk.messages) {
      ASSERT_TRUE(channel_offset.contains(message.channel_id));
      EXPECT_LT(channel_offset.at(message.channel_id), chunk.offset);
    }
  }
}

TEST_P(McapWriterFile, StatisticsCountWhatWasWritten) {
  ASSERT_EQ(file_.statistics.size(), 1u);
  const auto& statistics = file_.statistics.front();
  EXPECT_EQ(statistics.message_count, written_.size());
  EXPECT_EQ(statistics.schema_count, 3);
  EXPECT_EQ(statistics.channel_count, 5u);
  EXPECT_EQ(statistics.metadata_count, 2u);
  EXPECT_EQ(statistics.attachment_count, 0u);
  EXPECT_EQ(statistics.chunk_count, file_.chunks.size());
  EXPECT_GT(file_.chunks.size(), 5u);  // 4 KiB chunks
  EXPECT_EQ(stats_.chunks, file_.chunks.size());
  std::uint64_t start = UINT64_MAX;
  std::uint64_t end = 0;
  std::map<std::uint16_t, std::uint64_t> counts;
  for (const auto& message : written_) {
    start = std::min(start, message.log_time_ns);
    end = std::max(end, message.log_time_ns);
    ++counts[message.channel];
  }
  counts[channels_[4]] = 0;
  EXPECT_EQ(statistics.start_ns, start);
  EXPECT_EQ(statistics.end_ns, end);
  EXPECT_EQ(statistics.channel_message_counts, counts);
  EXPECT_EQ(stats_.messages, written_.size());
  EXPECT_EQ(stats_.messages_per_channel, counts);
}

TEST_P(McapWriterFile, MessagesComeBackInTheOrderWritten) {
  std::vector<mcap_test::Message> read;
  for (const auto& chunk : file_.chunks) {
    EXPECT_EQ(chunk.compression, std::get<1>(GetParam()) > 0 ? "zstd" : "");
    read.insert(read.end(), chunk.messages.begin(), chunk.messages.end());
  }
  ASSERT_EQ(read.size(), written_.size());
  std::map<ChannelId, std::uint32_t> sequence;
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].channel_id, written_[i].channel);
    EXPECT_EQ(read[i].log_time_ns, written_[i].log_time_ns);
    EXPECT_EQ(read[i].publish_time_ns, written_[i].publish_time_ns);
    EXPECT_EQ(read[i].data, written_[i].data);
    EXPECT_EQ(read[i].sequence, sequence[read[i].channel_id]++);
  }
}

TEST_P(McapWriterFile, ChunkIndexesPointAtChunksAndTheirMessageIndexes) {
  ASSERT_EQ(file_.chunk_indexes.size(), file_.chunks.size());
  std::size_t message_indexes_seen = 0;
  for (std::size_t i = 0; i < file_.chunks.size(); ++i) {
    const auto& index = file_.chunk_indexes[i];
    const auto& chunk = file_.chunks[i];
    const RawRecord* record = RecordAt(file_, index.chunk_start_offset);
    ASSERT_NE(record, nullptr);
    EXPECT_EQ(record->opcode, 0x06);
    EXPECT_EQ(index.chunk_start_offset, chunk.offset);
    EXPECT_EQ(index.chunk_length, chunk.length);
    EXPECT_EQ(index.compression, chunk.compression);
    EXPECT_EQ(index.compressed_size, chunk.stored.size());
    EXPECT_EQ(index.uncompressed_size, chunk.records.size());

    // The chunk's times are its messages' earliest and latest, whatever their order.
    std::uint64_t start = UINT64_MAX;
    std::uint64_t end = 0;
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> expected;
    for (const auto& message : chunk.messages) {
      start = std::min(start, message.log_time_ns);
      end = std::max(end, message.log_time_ns);
      expected[message.channel_id].emplace_back(message.log_time_ns, message.offset);
    }
    EXPECT_EQ(chunk.start_ns, start);
    EXPECT_EQ(chunk.end_ns, end);
    EXPECT_EQ(index.start_ns, start);
    EXPECT_EQ(index.end_ns, end);

    // Message indexes follow the chunk, one per channel in it, entries in log time order.
    ASSERT_EQ(index.message_index_offsets.size(), expected.size());
    std::uint64_t next = chunk.offset + chunk.length;
    std::uint64_t total = 0;
    for (auto& [channel, entries] : expected) {
      ASSERT_TRUE(index.message_index_offsets.contains(channel));
      const std::uint64_t at = index.message_index_offsets.at(channel);
      EXPECT_EQ(at, next);
      const auto found =
          std::find_if(file_.message_indexes.begin(), file_.message_indexes.end(),
                       [&](const auto& message_index) { return message_index.offset == at; });
      ASSERT_NE(found, file_.message_indexes.end());
      ++message_indexes_seen;
      EXPECT_EQ(found->channel_id, channel);
      std::sort(entries.begin(), entries.end());
      EXPECT_EQ(found->entries, entries);
      next += found->length;
      total += found->length;
    }
    EXPECT_EQ(index.message_index_length, total);
  }
  EXPECT_EQ(message_indexes_seen, file_.message_indexes.size());
}

TEST_P(McapWriterFile, MetadataIsIndexed) {
  ASSERT_EQ(file_.metadata.size(), 2u);
  EXPECT_EQ(file_.metadata[0].name, "scenario");
  EXPECT_EQ(file_.metadata[0].entries,
            (std::map<std::string, std::string>{{"name", "paper1"}, {"seed", "7"}}));
  EXPECT_EQ(file_.metadata[1].name, "midway");
  ASSERT_EQ(file_.metadata_indexes.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(file_.metadata_indexes[i].offset, file_.metadata[i].offset);
    EXPECT_EQ(file_.metadata_indexes[i].length, file_.metadata[i].length);
    EXPECT_EQ(file_.metadata_indexes[i].name, file_.metadata[i].name);
  }
}

INSTANTIATE_TEST_SUITE_P(BackgroundAndCompression, McapWriterFile,
                         ::testing::Combine(::testing::Bool(), ::testing::Values(0, 1, 9)));

TEST(McapWriter, RefusesUnknownChannelsAndNegativeTimes) {
  const std::string path = TempPath("refused");
  auto opened = McapWriter::Open(path);
  ASSERT_TRUE(opened.ok());
  McapWriter& writer = **opened;
  const ChannelId channel = writer.AddChannel(Spec("/a", "cyclops.Pose", kPoseSchema));
  const std::string data = R"({"x":1})";
  writer.Write(0, 1, 1, AsBytes(data));
  writer.Write(static_cast<ChannelId>(channel + 1), 1, 1, AsBytes(data));
  writer.Write(channel, -1, 1, AsBytes(data));
  writer.Write(channel, 1, -1, AsBytes(data));
  EXPECT_EQ(writer.stats().refused, 4u);
  EXPECT_EQ(writer.stats().messages, 0u);
  ASSERT_TRUE(writer.Close().ok());
  writer.Write(channel, 2, 2, AsBytes(data));  // after Close
  EXPECT_EQ(writer.stats().refused, 5u);
  EXPECT_EQ(writer.AddChannel(Spec("/late", "", "")), 0);

  const auto bytes = ReadFileBytes(path);
  const McapFile file = ParseMcap(bytes);
  EXPECT_TRUE(file.chunks.empty());
  ASSERT_EQ(file.statistics.size(), 1u);
  EXPECT_EQ(file.statistics[0].message_count, 0u);
  EXPECT_EQ(file.statistics[0].channel_message_counts.at(channel), 0u);
  std::filesystem::remove(path);
}

TEST(McapWriter, ReportsAFailedWriteAtClose) {
  if (!std::filesystem::exists("/dev/full")) {
    GTEST_SKIP() << "no /dev/full";
  }
  auto opened = McapWriter::Open("/dev/full", Options(1024));
  ASSERT_TRUE(opened.ok()) << opened.status().message();
  McapWriter& writer = **opened;
  const ChannelId channel = writer.AddChannel(Spec("/a", "", ""));
  const std::string data(300, 'x');
  for (int i = 0; i < 100; ++i) {
    writer.Write(channel, i, i, AsBytes(data));
  }
  const Status closed = writer.Close();
  EXPECT_EQ(closed.code(), StatusCode::kDataLoss);
  EXPECT_NE(closed.message().find("/dev/full"), std::string::npos) << closed.message();
  EXPECT_NE(closed.message().find("No space left"), std::string::npos) << closed.message();
  EXPECT_EQ(writer.Close().message(), closed.message());  // the same on a second call
}

TEST(McapWriter, RefusesAPathItCannotCreate) {
  const auto opened = McapWriter::Open("/nonexistent-dir/run.mcap");
  ASSERT_FALSE(opened.ok());
  EXPECT_EQ(opened.status().code(), StatusCode::kNotFound);
  EXPECT_NE(opened.status().message().find("/nonexistent-dir/run.mcap"), std::string::npos);
}

TEST(McapWriter, RefusesOptionsItCannotHonour) {
  const std::string path = TempPath("options");
  EXPECT_EQ(McapWriter::Open(path, Options(0)).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(McapWriter::Open(path, Options(4096, 99)).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(McapWriter::Open(path, Options(4096, -1)).status().code(),
            StatusCode::kInvalidArgument);
  std::filesystem::remove(path);
}

TEST(McapWriter, DestructorClosesTheFile) {
  const std::string path = TempPath("destructor");
  {
    auto opened = McapWriter::Open(path);
    ASSERT_TRUE(opened.ok());
    const ChannelId channel = (*opened)->AddChannel(Spec("/a", "", ""));
    const std::string data = "{}";
    (*opened)->Write(channel, 5, 5, AsBytes(data));
  }
  const auto bytes = ReadFileBytes(path);
  const McapFile file = ParseMcap(bytes);
  ASSERT_EQ(file.chunks.size(), 1u);
  EXPECT_EQ(file.chunks[0].messages.size(), 1u);
  std::filesystem::remove(path);
}

TEST(McapWriter, AMessageLargerThanAChunkGetsAChunkOfItsOwn) {
  const std::string path = TempPath("large");
  auto opened = McapWriter::Open(path, Options(4096));
  ASSERT_TRUE(opened.ok());
  McapWriter& writer = **opened;
  const ChannelId channel = writer.AddChannel(Spec("/blob", "", ""));
  const std::string blob(20'000, 'b');
  for (int i = 0; i < 50; ++i) {
    writer.Write(channel, i, i, AsBytes(blob));
  }
  ASSERT_TRUE(writer.Close().ok());
  const auto bytes = ReadFileBytes(path);
  const McapFile file = ParseMcap(bytes);
  ASSERT_EQ(file.chunks.size(), 50u);
  for (const auto& chunk : file.chunks) {
    ASSERT_EQ(chunk.messages.size(), 1u);
    EXPECT_EQ(chunk.messages[0].data, blob);
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace cyclops::comms::viewer
