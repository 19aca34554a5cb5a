#include "cyclops/truck/recording.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cyclops/truck/file_record_sink.hpp"
#include "cyclops/truck/record_payloads.hpp"

namespace cyclops::truck {
namespace {

namespace fs = std::filesystem;

class RecordingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("cyclops-recording-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // A recording of three records: a start, a frame-sized payload and an output.
  std::string WriteSample() {
    std::string path = Path("sample.cyrec");
    Result<RecordingWriter> w = RecordingWriter::Create(path, {{"origin", "test"}, {"k", "v"}});
    EXPECT_TRUE(w.ok()) << w.status().message();
    w->Write(RecordKind::kStart, TimePoint(Duration(1000)), {});
    std::vector<std::uint8_t> big(100000);
    for (std::size_t i = 0; i < big.size(); ++i) {
      big[i] = static_cast<std::uint8_t>(i * 7);
    }
    w->Write(RecordKind::kFrame, TimePoint(Duration(2000)), big);
    const std::vector<std::uint8_t> out = {1, 2, 3};
    w->Write(RecordKind::kStateOut, TimePoint(Duration(3000)), out);
    EXPECT_TRUE(w->Close().ok());
    EXPECT_EQ(w->records(), 3u);
    return path;
  }

  fs::path dir_;
};

TEST_F(RecordingTest, RoundTripsMetadataAndRecords) {
  const std::string path = WriteSample();
  Result<RecordingReader> r = RecordingReader::Open(path);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->Meta("origin"), "test");
  EXPECT_EQ(r->Meta("k"), "v");
  EXPECT_EQ(r->Meta("missing"), "");
  std::vector<Record> records;
  for (;;) {
    Result<std::optional<Record>> next = r->Next();
    ASSERT_TRUE(next.ok()) << next.status().message();
    if (!next->has_value()) {
      break;
    }
    records.push_back(std::move(**next));
  }
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0].kind, RecordKind::kStart);
  EXPECT_EQ(records[1].kind, RecordKind::kFrame);
  EXPECT_EQ(records[1].at, TimePoint(Duration(2000)));
  ASSERT_EQ(records[1].payload.size(), 100000u);
  EXPECT_EQ(records[1].payload[99999], static_cast<std::uint8_t>(99999 * 7));
  EXPECT_EQ(records[2].payload, (std::vector<std::uint8_t>{1, 2, 3}));
  EXPECT_FALSE(r->truncated());
  EXPECT_TRUE(IsOutput(RecordKind::kStateOut));
  EXPECT_FALSE(IsOutput(RecordKind::kFrame));
}

TEST_F(RecordingTest, ATornTailEndsTheRecordingAndSaysSo) {
  const std::string path = WriteSample();
  fs::resize_file(path, fs::file_size(path) - 2);  // the last record's CRC cut short
  Result<RecordingReader> r = RecordingReader::Open(path);
  ASSERT_TRUE(r.ok());
  int n = 0;
  for (;;) {
    Result<std::optional<Record>> next = r->Next();
    ASSERT_TRUE(next.ok());
    if (!next->has_value()) {
      break;
    }
    ++n;
  }
  EXPECT_EQ(n, 2);
  EXPECT_TRUE(r->truncated());
}

TEST_F(RecordingTest, ACorruptRecordIsAnErrorNamingIt) {
  const std::string path = WriteSample();
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-200, std::ios::end);  // inside the frame's payload
    f.put('\x55');
  }
  Result<RecordingReader> r = RecordingReader::Open(path);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->Next().ok());
  Result<std::optional<Record>> second = r->Next();
  ASSERT_FALSE(second.ok());
  EXPECT_NE(second.status().message().find("record 2: CRC mismatch"), std::string::npos)
      << second.status().message();
}

TEST_F(RecordingTest, RefusesWhatIsNotARecording) {
  const std::string path = Path("not.cyrec");
  std::ofstream(path) << "name: a scenario\n";
  Result<RecordingReader> r = RecordingReader::Open(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("not a Cyclops recording"), std::string::npos);
  EXPECT_FALSE(RecordingReader::Open(Path("missing.cyrec")).ok());
  EXPECT_FALSE(RecordingWriter::Create(Path("no/such/dir/x.cyrec"), {}).ok());
}

TEST_F(RecordingTest, FileCrcIsTheStandardCrc32) {
  const std::string path = Path("check.txt");
  std::ofstream(path) << "123456789";
  Result<std::uint32_t> crc = FileCrc32(path);
  ASSERT_TRUE(crc.ok());
  EXPECT_EQ(*crc, 0xCBF43926u);
  EXPECT_FALSE(FileCrc32(Path("missing")).ok());
}

TEST_F(RecordingTest, TheFileSinkKeepsTheOrderAndCompressesFramesLosslessly) {
  const std::string path = Path("sink.cyrec");
  Result<RecordingWriter> w = RecordingWriter::Create(path, {});
  ASSERT_TRUE(w.ok());
  cv::Mat frame(48, 64, CV_8UC1);
  cv::RNG(5).fill(frame, cv::RNG::UNIFORM, 0, 256);
  {
    FileRecordSink sink(std::move(w).value());
    for (int k = 0; k < 50; ++k) {
      const std::vector<std::uint8_t> fields = {static_cast<std::uint8_t>(k)};
      sink.PutFrame(TimePoint(Duration(2 * k)), fields, frame);
      sink.Put(RecordKind::kPoll, TimePoint(Duration(2 * k + 1)), {});
    }
    ASSERT_TRUE(sink.Close().ok());
    EXPECT_EQ(sink.records(), 100u);
  }
  Result<RecordingReader> r = RecordingReader::Open(path);
  ASSERT_TRUE(r.ok());
  for (int k = 0; k < 100; ++k) {
    Result<std::optional<Record>> next = r->Next();
    ASSERT_TRUE(next.ok() && next->has_value());
    const Record& rec = **next;
    EXPECT_EQ(rec.at, TimePoint(Duration(k)));
    if (k % 2 == 0) {
      ASSERT_EQ(rec.kind, RecordKind::kFrame);
      PayloadReader p(rec.payload);
      EXPECT_EQ(p.U8(), k / 2);
      const auto png = p.Bytes();
      EXPECT_TRUE(p.done());
      const cv::Mat back =
          cv::imdecode(std::vector<std::uint8_t>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
      EXPECT_EQ(cv::norm(back, frame, cv::NORM_INF), 0.0);
    } else {
      EXPECT_EQ(rec.kind, RecordKind::kPoll);
    }
  }
}

TEST_F(RecordingTest, AFileSinkThatFallsBehindStopsRecordingAndSaysSo) {
  Result<RecordingWriter> w = RecordingWriter::Create(Path("slow.cyrec"), {});
  ASSERT_TRUE(w.ok());
  const cv::Mat frame(480, 640, CV_8UC1, cv::Scalar(7));
  // Room for two frames in the queue, and a hundred offered at once.
  FileRecordSink sink(std::move(w).value(), std::size_t{2} * 640 * 480);
  for (int k = 0; k < 100; ++k) {
    sink.PutFrame(TimePoint(Duration(k)), {}, frame);
  }
  const Status closed = sink.Close();
  ASSERT_FALSE(closed.ok());
  EXPECT_NE(closed.message().find("fell behind"), std::string::npos) << closed.message();
  EXPECT_LT(sink.records(), 100u);
}

// A simulation's sink waits for the disk instead: every record is written, in order.
TEST_F(RecordingTest, AFileSinkThatWaitsForTheDiskLosesNothing) {
  Result<RecordingWriter> w = RecordingWriter::Create(Path("waits.cyrec"), {});
  ASSERT_TRUE(w.ok());
  const cv::Mat frame(480, 640, CV_8UC1, cv::Scalar(7));
  FileRecordSink sink(std::move(w).value(), std::size_t{2} * 640 * 480,
                      FileRecordSink::WhenBehind::kWait);
  for (int k = 0; k < 100; ++k) {
    sink.PutFrame(TimePoint(Duration(k)), {}, frame);
  }
  // Larger than the whole queue: it goes alone.
  const cv::Mat large(1200, 1600, CV_8UC1, cv::Scalar(9));
  sink.PutFrame(TimePoint(Duration(100)), {}, large);
  const Status closed = sink.Close();
  ASSERT_TRUE(closed.ok()) << closed.message();
  Result<RecordingReader> r = RecordingReader::Open(Path("waits.cyrec"));
  ASSERT_TRUE(r.ok()) << r.status().message();
  int frames = 0;
  while (true) {
    Result<std::optional<Record>> rec = r->Next();
    ASSERT_TRUE(rec.ok()) << rec.status().message();
    if (!rec->has_value()) {
      break;
    }
    if ((*rec)->kind == RecordKind::kFrame) {
      EXPECT_EQ((*rec)->at, TimePoint(Duration(frames)));
      ++frames;
    }
  }
  EXPECT_EQ(frames, 101);
}

TEST(RecordPayloadsTest, MessagesRoundTripBitForBit) {
  PlatoonState s;
  s.truck_id = 2;
  s.sequence = 77;
  s.stamp = TimePoint(Duration(123456789));
  s.mode = Mode::kDegraded;
  s.faults = 0x15;
  s.cause = 0x4;
  s.speed_mps = 0.1 + 0.2;  // not representable exactly: the bits must survive
  s.reference_mps = -0.0;
  s.gap_m = std::numeric_limits<double>::quiet_NaN();
  s.lane_offset_m = 1e-300;
  // lane_keeping_error_m unknown: absent, and so it must come back
  s.target_speed_mps = 1.2;
  s.target_gap_m = 0.6;
  s.path_curvature_per_m = -0.19;
  s.stop_platoon = true;
  PayloadWriter w;
  Put(w, s);
  PayloadReader r(w.bytes());
  const PlatoonState back = GetPlatoonState(r);
  EXPECT_TRUE(r.done());
  PayloadWriter again;
  Put(again, back);
  EXPECT_EQ(w.bytes(), again.bytes());
  EXPECT_EQ(back.mode, Mode::kDegraded);
  EXPECT_TRUE(std::signbit(back.reference_mps));
  EXPECT_TRUE(std::isnan(back.gap_m));
  EXPECT_EQ(back.speed_mps, 0.1 + 0.2);
  EXPECT_EQ(back.lane_offset_m, 1e-300);
  EXPECT_FALSE(back.lane_keeping_error_m.has_value());

  LidarReport report;
  report.stamp = TimePoint(Duration(5));
  report.ahead = TrailerEstimate{0.8, -0.01, 0.9, TimePoint(Duration(4))};
  PayloadWriter lw;
  Put(lw, report);
  PayloadReader lr(lw.bytes());
  const LidarReport lback = GetLidarReport(lr);
  EXPECT_TRUE(lr.done());
  ASSERT_TRUE(lback.ahead.has_value());
  EXPECT_EQ(lback.ahead->gap_m, 0.8);
}

TEST(RecordPayloadsTest, AShortPayloadIsDetected) {
  PayloadWriter w;
  Put(w, CenterCommand{});
  std::vector<std::uint8_t> cut = w.bytes();
  cut.pop_back();
  PayloadReader r(cut);
  (void)GetCenter(r);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.done());
}

}  // namespace
}  // namespace cyclops::truck
