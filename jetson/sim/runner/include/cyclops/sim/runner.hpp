#pragma once

// The lock-step runner (ARCHITECTURE.md 5, level 2): the world at 1 kHz with every truck's
// real firmware core, and beside each its real truck stack, fed by the simulator's
// perception, talking to its firmware over the in-memory cable and to the others through the
// platoon network model; the control centre follows the scenario's schedule; faults switch on
// and off at their times. Deterministic for a seed.
//
// Perception (the scenario's `perception.mode`): `sensors` runs the real lane detector, camera
// health and lidar tracker on each truck's rendered frames and simulated scans, as
// cyclops-truck does; `ground_truth` feeds the stack the simulator's truth at the rates and
// instants the sensors would give it (lane at the control rate, trailer gap at each completed
// lidar revolution): much faster, for controller studies and sweeps.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cyclops/common/byte_stream.hpp"
#include "cyclops/comms/viewer/viewer_sink.hpp"
#include "cyclops/sim/camera_renderer.hpp"
#include "cyclops/sim/run_record.hpp"
#include "cyclops/sim/scenario.hpp"
#include "cyclops/sim/track.hpp"
#include "cyclops/sim/viewer_options.hpp"
#include "cyclops/truck/truck_perception.hpp"
#include "cyclops/truck/truck_stack.hpp"

namespace cyclops::sim {

class World;

// A run watched and steered from outside (`cyclops-sim run --live`: the platoon network, so that
// cyclops-center and its dashboard see the simulated trucks and command them). The runner
// paces itself to it, tells it every truck's state after each control cycle, and asks it for
// the centre's command at each of the centre's periods: from the first one it gives, the
// outside centre replaces the scenario's schedule. A live run is as deterministic as what
// comes in from outside.
class LiveLink {
 public:
  virtual ~LiveLink() = default;
  // Called at every step: returns once the wall clock has caught up with `sim_s`.
  virtual void Pace(double sim_s) = 0;
  virtual void OnState(std::size_t truck, const PlatoonState& state) = 0;
  // The newest command since the last call, if any.
  virtual std::optional<CenterCommand> TakeCommand() = 0;
  // After every step: where the trucks are (for the centre's map; a truck knows only its lane).
  virtual void OnWorld(double /*t_s*/, const World& /*world*/) {}
  // Whether truck `truck`'s lane detector's picture is wanted now (perception on rendered
  // frames only), and the picture.
  virtual bool WantsLanePicture(std::size_t /*truck*/, double /*t_s*/) const { return false; }
  virtual void OnLanePicture(std::size_t /*truck*/, double /*t_s*/, const cv::Mat& /*picture*/) {}
};

// A run whose trucks' programs are processes of their own (`cyclops-sim serve`: ARCHITECTURE.md
// 5, level 3). The runner keeps the world with every truck's firmware core, the scenario's
// centre, obstacles and sensor faults, and judges the run from the world's truth as a lock-step
// run is judged; the host carries each truck's cable, camera frames and lidar to its process and
// the centre's commands onto the platoon network, and tells the runner what each truck says of
// itself there. The trucks hear each other over the network, not through the runner's model of
// it: V2V faults are the network's to inject.
class TruckHost {
 public:
  virtual ~TruckHost() = default;
  // Called at every step: returns once the wall clock has caught up with `sim_s`.
  virtual void Pace(double sim_s) = 0;
  // Moves the bytes waiting either way between the world's end of truck `truck`'s cable and
  // its process.
  virtual void Exchange(std::size_t truck, ByteStream& link) = 0;
  // The frame truck `truck`'s camera took at `sim_s` (only the pixels its perception reads).
  virtual void OnFrame(std::size_t truck, const cv::Mat& frame, double sim_s) = 0;
  // After every step: the lidars sweep the world as it is now; a truck with `lidar_out` set
  // (a lidar dropout fault) returns nothing.
  virtual void OnWorld(const World& world, const std::vector<bool>& lidar_out) = 0;
  virtual void OnCenter(const CenterCommand& command) = 0;
  // The newest state truck `truck` published of itself, if any yet.
  virtual std::optional<PlatoonState> Reported(std::size_t truck) const = 0;
};

struct RunOptions {
  // Called about once per simulated second with the simulated time done so far.
  std::function<void(double sim_s, double total_s)> progress;
  // Records every truck program's inputs and outputs in DIR/<truck>.cyrec
  // (truck/recording.hpp), for `cyclops-sim replay`.
  std::string record_dir;
  LiveLink* live = nullptr;
  // The trucks run elsewhere (see TruckHost); exclusive with `live` and `record_dir`.
  TruckHost* host = nullptr;
  // The run for the field's viewers (an MCAP file, a live Foxglove server: docs/viewers.md),
  // with the rates of viewer_options. A lock-step run's trucks only.
  comms::viewer::ViewerSink* viewer = nullptr;
  ViewerOptions viewer_options;
};

// The program a scenario's truck runs: its stack's configuration and, when the scenario's
// perception is `sensors`, its perception's. The runner and the replay of a recording build
// it here alike.
struct TruckProgramSpec {
  truck::TruckStackConfig stack;
  std::optional<truck::TruckPerceptionConfig> perception;
};
Result<TruckProgramSpec> ProgramSpecFor(const Scenario& scenario, std::size_t index);

// Whether a TruckHost can run the scenario: not with V2V or Jetson faults, which are the
// network's and the processes' (the reason names the file, the key and the truck).
Status CheckServable(const Scenario& scenario);

// Where RunOptions::record_dir puts a truck's recording.
std::string RecordingPath(const std::string& dir, const std::string& truck_name);

Result<RunRecord> RunScenario(const Scenario& scenario, const RunOptions& options = {});

// Whether a scenario's platoon fits its road as it starts: on a closed road the whole platoon,
// the leader's nose to the last trailer's tail, and the initial gap to the leader again, within
// one lap; on an open road every truck on it. A refusal says how long the platoon is and how
// much road there is. Reads each track once (a sweep checks every point).
class PlatoonFit {
 public:
  Status Check(const Scenario& scenario);

 private:
  std::map<std::string, Track> tracks_;
};

// A lock-step run is serial: one run on one core, a sweep one run per core. A program that runs
// them calls this once at start-up, so that OpenCV keeps each small image on the calling thread
// instead of handing it to a pool whose hand-offs cost more than they save (and whose workers
// compete with a sweep's runs). Process-wide.
void KeepImageWorkOnTheCallingThread();

// How far from its foot a run's camera draws the floor at full detail (FarFloor::from_m):
// beyond the lane detector's view, with a margin for the remap's neighbours. Camera health's
// grid reads farther, but no finer than the far floor's texels.
double FarFloorFrom(const CameraConfig& camera);

}  // namespace cyclops::sim
