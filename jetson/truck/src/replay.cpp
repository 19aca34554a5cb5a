#include "cyclops/truck/replay.hpp"

#include <algorithm>
#include <deque>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <vector>

#include "cyclops/common/clock.hpp"
#include "cyclops/truck/record_payloads.hpp"

namespace cyclops::truck {
namespace {

std::string SecondsText(TimePoint t) {
  return std::to_string(ToSeconds(t)) + " s";
}

// Walks the recording for the replay: inputs one at a time, the recorded outputs set aside
// (in order) for comparison.
class Cursor {
 public:
  explicit Cursor(RecordingReader& reader) : reader_(reader) {}

  // The next input; nothing at the end.
  Result<std::optional<Record>> NextInput() {
    if (pending_) {
      std::optional<Record> r = std::move(pending_);
      pending_.reset();
      return r;
    }
    return Fetch();
  }
  // The next input, left in place.
  Result<const Record*> PeekInput() {
    if (!pending_) {
      Result<std::optional<Record>> r = Fetch();
      if (!r.ok()) {
        return r.status();
      }
      pending_ = std::move(*r);
    }
    return pending_ ? &*pending_ : nullptr;
  }
  std::deque<Record>& recorded_outputs() { return outputs_; }

 private:
  Result<std::optional<Record>> Fetch() {
    for (;;) {
      Result<std::optional<Record>> r = reader_.Next();
      if (!r.ok() || !r->has_value() || !IsOutput((*r)->kind)) {
        return r;
      }
      outputs_.push_back(std::move(**r));
    }
  }

  RecordingReader& reader_;
  std::optional<Record> pending_;
  std::deque<Record> outputs_;
};

// The replayed program's firmware link: reads answer with what was recorded.
class ReplayLink final : public ByteStream {
 public:
  explicit ReplayLink(Cursor& cursor) : cursor_(cursor) {}

  Result<std::size_t> Read(std::span<std::uint8_t> buffer,
                           std::chrono::milliseconds /*timeout*/) override {
    Result<std::optional<Record>> next = cursor_.NextInput();
    if (!next.ok()) {
      Fail(next.status().message());
      return next.status();
    }
    if (!next->has_value() || (*next)->kind != RecordKind::kLinkRead) {
      Fail(std::string("the program read the link where the recording has ") +
           (next->has_value() ? ToString((*next)->kind) : "its end"));
      return Status(StatusCode::kDataLoss, failure_);
    }
    PayloadReader r((*next)->payload);
    if (r.Bool()) {
      const std::span<const std::uint8_t> bytes = r.Bytes();
      if (!r.done() || bytes.size() > buffer.size()) {
        Fail("a link read that does not fit the program's buffer");
        return Status(StatusCode::kDataLoss, failure_);
      }
      std::copy(bytes.begin(), bytes.end(), buffer.begin());
      return bytes.size();
    }
    const auto code = static_cast<StatusCode>(r.U8());
    return Status(code, r.String());
  }

  Status Write(std::span<const std::uint8_t> /*bytes*/) override {
    // The bytes are an output (the program's tap reports them); whether the write failed is
    // an input, recorded right after it.
    Result<const Record*> next = cursor_.PeekInput();
    if (!next.ok()) {
      Fail(next.status().message());  // a corrupt record is not skipped over
      return next.status();
    }
    if (*next == nullptr || (*next)->kind != RecordKind::kLinkWriteError) {
      return Status::Ok();
    }
    PayloadReader r((*next)->payload);
    const auto code = static_cast<StatusCode>(r.U8());
    Status failed(code, r.String());
    (void)cursor_.NextInput();
    return failed;
  }

  const std::string& failure() const { return failure_; }

 private:
  void Fail(const std::string& why) {
    if (failure_.empty()) {
      failure_ = why;
    }
  }

  Cursor& cursor_;
  std::string failure_;
};

// Collects what the replayed program produces.
class OutputCollector final : public RecordSink {
 public:
  void Put(RecordKind kind, TimePoint at, std::span<const std::uint8_t> payload) override {
    if (IsOutput(kind)) {
      outputs_.push_back({kind, at, std::vector<std::uint8_t>(payload.begin(), payload.end())});
    }
  }
  void PutFrame(TimePoint /*at*/, std::span<const std::uint8_t> /*fields*/,
                const cv::Mat& /*frame*/) override {}  // an input: nothing to compare
  std::deque<Record>& outputs() { return outputs_; }

 private:
  std::deque<Record> outputs_;
};

std::string Describe(const Record& r) {
  return std::string(ToString(r.kind)) + " at " + SecondsText(r.at) + " (" +
         std::to_string(r.payload.size()) + " bytes)";
}

// Compares what both sides have produced so far; false at the first difference.
bool Compare(std::deque<Record>& recorded, std::deque<Record>& replayed, ReplayReport& report) {
  while (!recorded.empty() && !replayed.empty()) {
    const Record& a = recorded.front();
    const Record& b = replayed.front();
    if (a.kind != b.kind || a.at != b.at || a.payload != b.payload) {
      report.identical = false;
      std::string where;
      if (a.kind == b.kind && a.at == b.at && a.payload.size() == b.payload.size()) {
        const auto diff = std::mismatch(a.payload.begin(), a.payload.end(), b.payload.begin());
        where = ", first differing byte " + std::to_string(diff.first - a.payload.begin());
      }
      report.divergence = "output " + std::to_string(report.outputs_compared + 1) + ": recorded " +
                          Describe(a) + ", replayed " + Describe(b) + where;
      return false;
    }
    recorded.pop_front();
    replayed.pop_front();
    ++report.outputs_compared;
  }
  return true;
}

Result<cv::Mat> DecodeFrame(std::span<const std::uint8_t> png) {
  std::vector<std::uint8_t> buffer(png.begin(), png.end());
  cv::Mat frame = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  if (frame.empty()) {
    return Status(StatusCode::kDataLoss, "a camera frame that does not decode");
  }
  return frame;
}

}  // namespace

Result<ReplayReport> Replay(RecordingReader& reader, const ProgramFactory& make_program,
                            ReplayObserver* observer) {
  ReplayReport report;
  Cursor cursor(reader);
  ReplayLink link(cursor);
  ManualClock clock;
  OutputCollector produced;
  std::unique_ptr<TruckProgram> program;
  const auto malformed = [&](const Record& r) {
    return Status(StatusCode::kDataLoss, "record " + std::to_string(reader.records()) + " (" +
                                             ToString(r.kind) + "): malformed payload");
  };

  for (;;) {
    Result<std::optional<Record>> next = cursor.NextInput();
    if (!next.ok()) {
      return next.status();
    }
    if (!next->has_value()) {
      break;
    }
    const Record& rec = **next;
    ++report.inputs;
    clock.Set(rec.at);
    if (rec.kind == RecordKind::kStart) {
      program.reset();  // a restarted process knows nothing of the last one
      Result<std::unique_ptr<TruckProgram>> made = make_program(link, clock, &produced);
      if (!made.ok()) {
        return made.status();
      }
      program = std::move(made).value();
      ++report.starts;
    } else if (program == nullptr) {
      return Status(StatusCode::kDataLoss,
                    std::string("the recording has a ") + ToString(rec.kind) + " before its start");
    } else {
      PayloadReader r(rec.payload);
      switch (rec.kind) {
        case RecordKind::kPoll:
          program->Poll();
          break;
        case RecordKind::kFrame: {
          const TimePoint stamp = r.Time();
          const double speed_mps = r.F64();
          const bool deliver = r.Bool();
          const auto png = r.Bytes();
          if (!r.done()) {
            return malformed(rec);
          }
          Result<cv::Mat> frame = DecodeFrame(png);
          if (!frame.ok()) {
            return frame.status();
          }
          (void)program->OnFrame(*frame, stamp, speed_mps, deliver);
          if (observer != nullptr) {
            observer->OnFrame(stamp, *frame, *program);
          }
          ++report.frames;
          break;
        }
        case RecordKind::kScan: {
          const double angle_min = r.F64();
          const double increment = r.F64();
          const TimePoint stamp = r.Time();
          const std::uint32_t n = r.U32();
          if (n != r.remaining() / 4) {
            return malformed(rec);
          }
          std::vector<float> ranges(n);
          for (float& v : ranges) {
            v = r.F32();
          }
          if (!r.done()) {
            return malformed(rec);
          }
          (void)program->OnScan(angle_min, increment, ranges, stamp);
          if (observer != nullptr) {
            observer->OnScan(stamp, angle_min, increment, ranges);
          }
          ++report.scans;
          break;
        }
        case RecordKind::kLane:
          program->OnLane(GetLane(r));
          break;
        case RecordKind::kCamera:
          program->OnCamera(GetCameraReport(r));
          break;
        case RecordKind::kLidar:
          program->OnLidar(GetLidarReport(r));
          break;
        case RecordKind::kPlatoonState:
          program->OnPlatoonState(GetPlatoonState(r));
          break;
        case RecordKind::kCenter:
          program->OnCenter(GetCenter(r));
          break;
        case RecordKind::kControlStep:
          program->ControlStep(r.F64());
          if (observer != nullptr) {
            observer->OnControlStep(rec.at, *program);
          }
          ++report.control_steps;
          break;
        case RecordKind::kShutdown:
          program->BeginShutdown();
          break;
        default:
          report.identical = false;
          report.divergence = std::string("the recording has a ") + ToString(rec.kind) + " at " +
                              SecondsText(rec.at) +
                              " where the replayed program did not ask for one";
          return report;
      }
      if (rec.kind != RecordKind::kPoll && rec.kind != RecordKind::kFrame &&
          rec.kind != RecordKind::kScan && !r.done()) {
        return malformed(rec);
      }
    }
    if (!link.failure().empty()) {
      if (reader.truncated()) {
        break;  // the recording was cut off inside this poll: that is its end
      }
      report.identical = false;
      report.divergence = "at " + SecondsText(rec.at) + ": " + link.failure();
      return report;
    }
    if (!Compare(cursor.recorded_outputs(), produced.outputs(), report)) {
      return report;
    }
  }
  report.truncated = reader.truncated();
  if (!Compare(cursor.recorded_outputs(), produced.outputs(), report)) {
    return report;
  }
  // A torn recording lost the outputs of its last moments; the replay may go on producing them.
  if (report.truncated) {
    produced.outputs().clear();
  }
  if (!cursor.recorded_outputs().empty() || !produced.outputs().empty()) {
    report.identical = false;
    report.divergence = cursor.recorded_outputs().empty()
                            ? "the replay produced " + Describe(produced.outputs().front()) +
                                  " after the recording ended"
                            : "the recording has " + Describe(cursor.recorded_outputs().front()) +
                                  " that the replay never produced";
  }
  return report;
}

}  // namespace cyclops::truck
