#include "cyclops/sim/replay_recording.hpp"

#include <cstdlib>
#include <optional>

#include "cyclops/comms/viewer/platoon_channels.hpp"
#include "cyclops/sim/runner.hpp"
#include "cyclops/sim/scenario.hpp"
#include "cyclops/truck/recording.hpp"
#include "truck_viewer.hpp"
#include "viewer_writer.hpp"

namespace cyclops::sim {
namespace {

// The replayed truck as a viewer sees it: one truck's channels, and the platoon's event channel
// for its mode changes.
class ReplayViewer final : public truck::ReplayObserver {
 public:
  ReplayViewer(comms::viewer::ViewerSink& sink, const ViewerOptions& options,
               const std::string& truck, const Scenario& scenario, std::size_t index)
      : writer_(sink, options.queue_limit, options.jpeg_quality),
        events_(writer_.AddChannel(comms::viewer::PlatoonEventChannel("/events"))),
        truck_(writer_, events_,
               {truck, scenario.GeometryOf(index).lidar_forward_m, scenario.camera.render,
                scenario.perception.mode == PerceptionMode::kSensors, options.camera_hz,
                options.lane_picture_scale}) {}

  void OnFrame(TimePoint stamp, const cv::Mat& frame, const truck::TruckProgram& program) override {
    const double t_s = ToSeconds(stamp);
    if (!truck_.WantsFrame(t_s)) {
      return;
    }
    const truck::TruckPerception* perception = program.perception();
    truck_.OnFrame(t_s, stamp.time_since_epoch().count(), frame,
                   perception != nullptr ? perception->CaptureLaneOverlay(frame) : std::nullopt,
                   perception != nullptr ? perception->lane_view() : nullptr);
  }
  void OnScan(TimePoint stamp, double angle_min_rad, double angle_increment_rad,
              std::span<const float> ranges_m) override {
    truck_.OnScan(stamp.time_since_epoch().count(), angle_min_rad, angle_increment_rad, ranges_m);
  }
  void OnControlStep(TimePoint at, const truck::TruckProgram& program) override {
    truck_.OnState(at.time_since_epoch().count(), program.stack().state());
  }
  void Finish() { writer_.Finish(); }

 private:
  ViewerWriter writer_;
  comms::viewer::ChannelId events_;
  TruckViewer truck_;
};

}  // namespace

Result<SimReplay> ReplayRecording(const std::string& path, comms::viewer::ViewerSink* viewer,
                                  const ViewerOptions& viewer_options) {
  Result<truck::RecordingReader> reader = truck::RecordingReader::Open(path);
  if (!reader.ok()) {
    return reader.status();
  }
  if (reader->Meta("origin") != "cyclops-sim") {
    return Status(StatusCode::kInvalidArgument,
                  path + ": not a simulator recording (origin '" + reader->Meta("origin") + "')");
  }
  SimReplay out;
  out.scenario = reader->Meta("scenario");
  out.truck = reader->Meta("truck");
  Result<Scenario> scenario = Scenario::Load(out.scenario);
  if (!scenario.ok()) {
    return Status(scenario.status().code(),
                  path + ": the scenario it was recorded from: " + scenario.status().message());
  }
  Result<std::uint32_t> crc = truck::FileCrc32(out.scenario);
  if (!crc.ok()) {
    return crc.status();
  }
  if (std::to_string(*crc) != reader->Meta("scenario_crc32")) {
    return Status(StatusCode::kFailedPrecondition,
                  path + ": " + out.scenario +
                      " has changed since the recording: a replay would run another program");
  }
  std::size_t index = scenario->trucks.size();
  for (std::size_t i = 0; i < scenario->trucks.size(); ++i) {
    if (scenario->trucks[i].name == out.truck) {
      index = i;
    }
  }
  if (index == scenario->trucks.size() || std::to_string(index) != reader->Meta("truck_index")) {
    return Status(StatusCode::kInvalidArgument,
                  path + ": the scenario has no truck '" + out.truck + "' at its recorded place");
  }
  const Result<TruckProgramSpec> spec_or = ProgramSpecFor(*scenario, index);
  if (!spec_or.ok()) {
    return spec_or.status();
  }
  const TruckProgramSpec& spec = *spec_or;
  const truck::ProgramFactory make = [&spec](ByteStream& link, const Clock& clock,
                                             truck::RecordSink* sink) {
    return truck::TruckProgram::Create(spec.stack, spec.perception, link, clock, sink);
  };
  std::optional<ReplayViewer> shown;
  if (viewer != nullptr) {
    shown.emplace(*viewer, viewer_options, out.truck, *scenario, index);
  }
  Result<truck::ReplayReport> report = truck::Replay(*reader, make, shown ? &*shown : nullptr);
  if (shown) {
    shown->Finish();
  }
  if (!report.ok()) {
    return Status(report.status().code(), path + ": " + report.status().message());
  }
  out.report = std::move(report).value();
  return out;
}

}  // namespace cyclops::sim
