#pragma once

// The truck program's core, one object that cyclops-truck runs on a truck and the simulator
// runs for each simulated truck: perception (when the truck sees through its own camera and
// lidar) and the truck stack, behind one set of inputs. Every input and output passes through
// here, so that with a sink attached all of them are recorded (recording.hpp), and a replay
// (replay.hpp) that feeds the inputs back through a fresh program reproduces the outputs.
//
// The program reads its clock, never the wall: on a truck, give it a LatchedClock latched once
// per loop, so that each input is stamped with the instant the program acted on it.

#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <span>

#include "cyclops/common/byte_stream.hpp"
#include "cyclops/common/clock.hpp"
#include "cyclops/truck/recording.hpp"
#include "cyclops/truck/truck_perception.hpp"
#include "cyclops/truck/truck_stack.hpp"

namespace cyclops::truck {

// PNG, lossless: a replay must see the pixels perception saw.
std::vector<std::uint8_t> EncodeFrame(const cv::Mat& frame);
// A kFrame record's payload: its fields, then the frame as length-prefixed PNG.
std::vector<std::uint8_t> FramePayload(std::span<const std::uint8_t> fields, const cv::Mat& frame);

// Where a program's records go: a file (record_sinks.hpp), or a replay's comparison.
class RecordSink {
 public:
  virtual ~RecordSink() = default;
  virtual void Put(RecordKind kind, TimePoint at, std::span<const std::uint8_t> payload) = 0;
  // A camera frame, not yet compressed: a sink may compress it elsewhere, or not at all.
  virtual void PutFrame(TimePoint at, std::span<const std::uint8_t> fields, const cv::Mat& frame) {
    Put(RecordKind::kFrame, at, FramePayload(fields, frame));
  }
};

class TruckProgram {
 public:
  // Without perception the truck's estimates come through OnLane, OnCamera and OnLidar (the
  // simulator's ground truth).
  TruckProgram(const TruckStackConfig& stack, std::optional<TruckPerception> perception,
               ByteStream& link, const Clock& clock, RecordSink* sink = nullptr);
  // The same from perception's configuration (none: no perception); an error if perception
  // cannot be built from it.
  static Result<std::unique_ptr<TruckProgram>> Create(
      const TruckStackConfig& stack, const std::optional<TruckPerceptionConfig>& perception,
      ByteStream& link, const Clock& clock, RecordSink* sink = nullptr);
  ~TruckProgram();
  TruckProgram(const TruckProgram&) = delete;
  TruckProgram& operator=(const TruckProgram&) = delete;

  // Services the firmware link (handshake, telemetry, commands due).
  void Poll();

  // Perception on a camera frame captured at `stamp`: camera health and the lane detector. The
  // camera's verdict goes to the stack, and the lane estimate too unless `deliver_lane` is false
  // (a simulated lane-loss fault).
  std::optional<LaneEstimate> OnFrame(const cv::Mat& frame, TimePoint stamp, double speed_mps,
                                      bool deliver_lane = true);
  // Perception on a lidar revolution measured at `stamp`; its verdict goes to the stack.
  std::optional<TrailerEstimate> OnScan(double angle_min_rad, double angle_increment_rad,
                                        std::span<const float> ranges_m, TimePoint stamp);

  void OnLane(const LaneEstimate& lane);
  void OnCamera(const CameraReport& camera);
  void OnLidar(const LidarReport& report);
  void OnPlatoonState(const PlatoonState& state);
  void OnCenter(const CenterCommand& command);

  void ControlStep(double dt_s);
  void BeginShutdown();

  const TruckStack& stack() const { return *stack_; }
  // Null without perception.
  const TruckPerception* perception() const { return perception_ ? &*perception_ : nullptr; }

 private:
  class LinkTap;

  void Record(RecordKind kind, std::span<const std::uint8_t> payload = {});

  const Clock& clock_;
  RecordSink* sink_;
  std::unique_ptr<LinkTap> tap_;  // before the stack, which talks through it
  std::optional<TruckPerception> perception_;
  std::unique_ptr<TruckStack> stack_;
};

}  // namespace cyclops::truck
