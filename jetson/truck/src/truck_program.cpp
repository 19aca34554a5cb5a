#include "cyclops/truck/truck_program.hpp"

#include <opencv2/imgcodecs.hpp>

#include "cyclops/truck/record_payloads.hpp"

namespace cyclops::truck {

// Records every read and write of the firmware link on their way through.
class TruckProgram::LinkTap final : public ByteStream {
 public:
  LinkTap(ByteStream& inner, const Clock& clock, RecordSink* sink)
      : inner_(inner), clock_(clock), sink_(sink) {}

  Result<std::size_t> Read(std::span<std::uint8_t> buffer,
                           std::chrono::milliseconds timeout) override {
    Result<std::size_t> n = inner_.Read(buffer, timeout);
    if (sink_ != nullptr) {
      PayloadWriter w;
      w.Bool(n.ok());
      if (n.ok()) {
        w.Bytes(buffer.first(*n));
      } else {
        w.U8(static_cast<std::uint8_t>(n.status().code()));
        w.String(n.status().message());
      }
      sink_->Put(RecordKind::kLinkRead, clock_.Now(), w.bytes());
    }
    return n;
  }

  Status Write(std::span<const std::uint8_t> bytes) override {
    if (sink_ != nullptr) {
      sink_->Put(RecordKind::kLinkWrite, clock_.Now(), bytes);
    }
    Status s = inner_.Write(bytes);
    if (sink_ != nullptr && !s.ok()) {
      PayloadWriter w;
      w.U8(static_cast<std::uint8_t>(s.code()));
      w.String(s.message());
      sink_->Put(RecordKind::kLinkWriteError, clock_.Now(), w.bytes());
    }
    return s;
  }

 private:
  ByteStream& inner_;
  const Clock& clock_;
  RecordSink* sink_;
};

std::vector<std::uint8_t> EncodeFrame(const cv::Mat& frame) {
  std::vector<std::uint8_t> png;
  // Run-length coding at the fastest level: a truck records 30 frames a second beside its
  // perception, and a camera's noise defeats longer matches anyway.
  cv::imencode(
      ".png", frame, png,
      {cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_RLE});
  return png;
}

std::vector<std::uint8_t> FramePayload(std::span<const std::uint8_t> fields, const cv::Mat& frame) {
  PayloadWriter w;
  for (const std::uint8_t b : fields) {
    w.U8(b);
  }
  w.Bytes(EncodeFrame(frame));
  return w.Take();
}

TruckProgram::TruckProgram(const TruckStackConfig& stack, std::optional<TruckPerception> perception,
                           ByteStream& link, const Clock& clock, RecordSink* sink)
    : clock_(clock),
      sink_(sink),
      tap_(std::make_unique<LinkTap>(link, clock, sink)),
      perception_(std::move(perception)) {
  Record(RecordKind::kStart);  // before the stack exists: it may speak on the link at once
  stack_ = std::make_unique<TruckStack>(stack, *tap_, clock);
}

Result<std::unique_ptr<TruckProgram>> TruckProgram::Create(
    const TruckStackConfig& stack, const std::optional<TruckPerceptionConfig>& perception,
    ByteStream& link, const Clock& clock, RecordSink* sink) {
  std::optional<TruckPerception> built;
  if (perception) {
    Result<TruckPerception> p = TruckPerception::Create(*perception);
    if (!p.ok()) {
      return p.status();
    }
    built.emplace(std::move(p).value());
  }
  return std::make_unique<TruckProgram>(stack, std::move(built), link, clock, sink);
}

TruckProgram::~TruckProgram() = default;

void TruckProgram::Record(RecordKind kind, std::span<const std::uint8_t> payload) {
  if (sink_ != nullptr) {
    sink_->Put(kind, clock_.Now(), payload);
  }
}

void TruckProgram::Poll() {
  Record(RecordKind::kPoll);
  stack_->Poll();
}

std::optional<LaneEstimate> TruckProgram::OnFrame(const cv::Mat& frame, TimePoint stamp,
                                                  double speed_mps, bool deliver_lane) {
  if (sink_ != nullptr) {
    PayloadWriter w;
    w.Time(stamp);
    w.F64(speed_mps);
    w.Bool(deliver_lane);
    sink_->PutFrame(clock_.Now(), w.bytes(), frame);
  }
  if (!perception_) {
    return std::nullopt;  // nothing to see with: the stack's camera timeout will say so
  }
  std::optional<LaneEstimate> lane = perception_->OnFrame(frame, stamp, speed_mps);
  stack_->OnCamera(perception_->Camera(stamp));
  if (lane && deliver_lane) {
    stack_->OnLane(*lane);
  }
  if (sink_ != nullptr) {
    PayloadWriter w;
    w.Bool(lane.has_value());
    if (lane) {
      Put(w, *lane);
    }
    Record(RecordKind::kLaneOut, w.bytes());
  }
  return lane;
}

std::optional<TrailerEstimate> TruckProgram::OnScan(double angle_min_rad,
                                                    double angle_increment_rad,
                                                    std::span<const float> ranges_m,
                                                    TimePoint stamp) {
  if (sink_ != nullptr) {
    PayloadWriter w;
    w.F64(angle_min_rad);
    w.F64(angle_increment_rad);
    w.Time(stamp);
    w.U32(static_cast<std::uint32_t>(ranges_m.size()));
    for (const float r : ranges_m) {
      w.F32(r);
    }
    Record(RecordKind::kScan, w.bytes());
  }
  if (!perception_) {
    return std::nullopt;
  }
  std::optional<TrailerEstimate> ahead = perception_->OnScan(
      angle_min_rad, angle_increment_rad, ranges_m, stamp, stack_->state().path_curvature_per_m);
  stack_->OnLidar({stamp, ahead});
  if (sink_ != nullptr) {
    PayloadWriter w;
    w.Bool(ahead.has_value());
    if (ahead) {
      Put(w, *ahead);
    }
    Record(RecordKind::kTrailerOut, w.bytes());
  }
  return ahead;
}

void TruckProgram::OnLane(const LaneEstimate& lane) {
  if (sink_ != nullptr) {
    PayloadWriter w;
    Put(w, lane);
    Record(RecordKind::kLane, w.bytes());
  }
  stack_->OnLane(lane);
}

void TruckProgram::OnCamera(const CameraReport& camera) {
  if (sink_ != nullptr) {
    PayloadWriter w;
    Put(w, camera);
    Record(RecordKind::kCamera, w.bytes());
  }
  stack_->OnCamera(camera);
}

void TruckProgram::OnLidar(const LidarReport& report) {
  if (sink_ != nullptr) {
    PayloadWriter w;
    Put(w, report);
    Record(RecordKind::kLidar, w.bytes());
  }
  stack_->OnLidar(report);
}

void TruckProgram::OnPlatoonState(const PlatoonState& state) {
  if (sink_ != nullptr) {
    PayloadWriter w;
    Put(w, state);
    Record(RecordKind::kPlatoonState, w.bytes());
  }
  stack_->OnPlatoonState(state);
}

void TruckProgram::OnCenter(const CenterCommand& command) {
  if (sink_ != nullptr) {
    PayloadWriter w;
    Put(w, command);
    Record(RecordKind::kCenter, w.bytes());
  }
  stack_->OnCenter(command);
}

void TruckProgram::ControlStep(double dt_s) {
  if (sink_ != nullptr) {
    PayloadWriter w;
    w.F64(dt_s);
    Record(RecordKind::kControlStep, w.bytes());
  }
  stack_->ControlStep(dt_s);
  if (sink_ != nullptr) {
    PayloadWriter w;
    Put(w, stack_->state());
    w.F64(stack_->steer_rad());
    w.F64(stack_->gap_reference_m());
    w.U32(stack_->decision().cause);
    Record(RecordKind::kStateOut, w.bytes());
  }
}

void TruckProgram::BeginShutdown() {
  Record(RecordKind::kShutdown);
  stack_->BeginShutdown();
}

}  // namespace cyclops::truck
