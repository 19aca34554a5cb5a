#include "cyclops/truck/recording.hpp"

#include <array>
#include <cerrno>
#include <cstring>

#include "cyclops/framing/crc32.hpp"
#include "cyclops/truck/record_payloads.hpp"

namespace cyclops::truck {
namespace {

constexpr std::array<std::uint8_t, 8> kMagic = {'C', 'Y', 'C', 'R', 'E', 'C', '\r', '\n'};
// 2: a V2V state carries the gap reference.
// 3: lane estimates say where their preview point is; 4: trailer estimates carry no closing
// rate, and frames and scans one time, their stamp
constexpr std::uint32_t kVersion = 5;
// kind, time, length
constexpr std::size_t kRecordHeaderBytes = 1 + 8 + 4;
// A record larger than this is corruption, not data (a raw 4K frame is 25 MB).
constexpr std::uint32_t kMaxPayloadBytes = 64u << 20;

std::uint32_t LittleU32(std::span<const std::uint8_t> b) {
  return static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
         static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
}

}  // namespace

Result<std::uint32_t> FileCrc32(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Status(StatusCode::kNotFound, path + ": cannot read: " + std::strerror(errno));
  }
  framing::Crc32 crc;
  std::array<std::uint8_t, 4096> buffer{};
  while (in) {
    in.read(reinterpret_cast<char*>(buffer.data()), buffer.size());
    crc.Update(std::span(buffer).first(static_cast<std::size_t>(in.gcount())));
  }
  return crc.value();
}

bool IsOutput(RecordKind kind) {
  return static_cast<std::uint8_t>(kind) >= static_cast<std::uint8_t>(RecordKind::kLinkWrite);
}

const char* ToString(RecordKind kind) {
  switch (kind) {
    case RecordKind::kStart:
      return "start";
    case RecordKind::kPoll:
      return "poll";
    case RecordKind::kLinkRead:
      return "link_read";
    case RecordKind::kLinkWriteError:
      return "link_write_error";
    case RecordKind::kFrame:
      return "frame";
    case RecordKind::kScan:
      return "scan";
    case RecordKind::kLane:
      return "lane";
    case RecordKind::kCamera:
      return "camera";
    case RecordKind::kLidar:
      return "lidar";
    case RecordKind::kPlatoonState:
      return "platoon_state";
    case RecordKind::kCenter:
      return "center";
    case RecordKind::kControlStep:
      return "control_step";
    case RecordKind::kShutdown:
      return "shutdown";
    case RecordKind::kLinkWrite:
      return "link_write";
    case RecordKind::kLaneOut:
      return "lane_out";
    case RecordKind::kTrailerOut:
      return "trailer_out";
    case RecordKind::kStateOut:
      return "state_out";
  }
  return "unknown";
}

Result<RecordingWriter> RecordingWriter::Create(const std::string& path,
                                                const RecordingMetadata& metadata) {
  RecordingWriter w(path);
  w.out_.open(path, std::ios::binary | std::ios::trunc);
  if (!w.out_) {
    return Status(StatusCode::kUnavailable,
                  path + ": cannot create the recording: " + std::strerror(errno));
  }
  PayloadWriter header;
  header.U32(kVersion);
  header.U32(static_cast<std::uint32_t>(metadata.size()));
  for (const auto& [key, value] : metadata) {
    header.String(key);
    header.String(value);
  }
  w.Put(kMagic);
  w.Put(header.bytes());
  if (!w.status_.ok()) {
    return w.status_;
  }
  return w;
}

void RecordingWriter::Put(std::span<const std::uint8_t> bytes) {
  if (!status_.ok()) {
    return;
  }
  out_.write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  if (!out_) {
    status_ = Status(StatusCode::kDataLoss, path_ + ": writing the recording failed after " +
                                                std::to_string(records_) + " records");
    return;
  }
  bytes_ += bytes.size();
}

void RecordingWriter::Write(RecordKind kind, TimePoint at, std::span<const std::uint8_t> payload) {
  if (!status_.ok()) {
    return;
  }
  PayloadWriter head;
  head.U8(static_cast<std::uint8_t>(kind));
  head.Time(at);
  head.U32(static_cast<std::uint32_t>(payload.size()));
  framing::Crc32 crc;
  crc.Update(head.bytes());
  crc.Update(payload);
  PayloadWriter tail;
  tail.U32(crc.value());
  Put(head.bytes());
  Put(payload);
  Put(tail.bytes());
  if (status_.ok()) {
    ++records_;
  }
}

Status RecordingWriter::Close() {
  if (out_.is_open()) {
    out_.close();
    if (!out_ && status_.ok()) {
      status_ = Status(StatusCode::kDataLoss, path_ + ": closing the recording failed");
    }
  }
  return status_;
}

Result<RecordingReader> RecordingReader::Open(const std::string& path) {
  RecordingReader r(path);
  r.in_.open(path, std::ios::binary);
  if (!r.in_) {
    return Status(StatusCode::kNotFound, path + ": cannot open: " + std::strerror(errno));
  }
  std::array<std::uint8_t, 8> magic{};
  std::array<std::uint8_t, 8> counts{};
  if (!r.Get(magic) || magic != kMagic) {
    return Status(StatusCode::kInvalidArgument, path + ": not a Cyclops recording");
  }
  if (!r.Get(counts)) {
    return Status(StatusCode::kDataLoss, path + ": truncated header");
  }
  const std::uint32_t version = LittleU32(std::span(counts).first(4));
  if (version != kVersion) {
    return Status(StatusCode::kInvalidArgument,
                  path + ": recording format version " + std::to_string(version) +
                      ", this build reads " + std::to_string(kVersion));
  }
  const std::uint32_t pairs = LittleU32(std::span(counts).subspan(4));
  for (std::uint32_t i = 0; i < pairs; ++i) {
    std::array<std::string, 2> kv;
    for (std::string& s : kv) {
      std::array<std::uint8_t, 4> n{};
      if (!r.Get(n) || LittleU32(n) > 1u << 20) {
        return Status(StatusCode::kDataLoss, path + ": truncated or corrupt metadata");
      }
      s.resize(LittleU32(n));
      if (!r.Get(std::span(reinterpret_cast<std::uint8_t*>(s.data()), s.size()))) {
        return Status(StatusCode::kDataLoss, path + ": truncated metadata");
      }
    }
    r.metadata_.emplace_back(std::move(kv[0]), std::move(kv[1]));
  }
  return r;
}

std::string RecordingReader::Meta(const std::string& key) const {
  for (const auto& [k, v] : metadata_) {
    if (k == key) {
      return v;
    }
  }
  return {};
}

bool RecordingReader::Get(std::span<std::uint8_t> bytes) {
  in_.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return static_cast<std::size_t>(in_.gcount()) == bytes.size();
}

Result<std::optional<Record>> RecordingReader::Next() {
  std::array<std::uint8_t, kRecordHeaderBytes> head{};
  in_.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
  const auto got = static_cast<std::size_t>(in_.gcount());
  if (got == 0) {
    return std::optional<Record>();
  }
  if (got < head.size()) {
    truncated_ = true;
    return std::optional<Record>();
  }
  PayloadReader h(head);
  Record rec;
  rec.kind = static_cast<RecordKind>(h.U8());
  rec.at = h.Time();
  const std::uint32_t length = h.U32();
  const std::string where = path_ + ": record " + std::to_string(records_ + 1);
  if (length > kMaxPayloadBytes) {
    return Status(StatusCode::kDataLoss,
                  where + ": corrupt (a payload of " + std::to_string(length) + " bytes)");
  }
  rec.payload.resize(length);
  std::array<std::uint8_t, 4> crc_bytes{};
  if (!Get(rec.payload) || !Get(crc_bytes)) {
    truncated_ = true;
    return std::optional<Record>();
  }
  framing::Crc32 crc;
  crc.Update(head);
  crc.Update(rec.payload);
  if (crc.value() != LittleU32(crc_bytes)) {
    return Status(StatusCode::kDataLoss, where + ": CRC mismatch");
  }
  ++records_;
  return std::optional<Record>(std::move(rec));
}

}  // namespace cyclops::truck
