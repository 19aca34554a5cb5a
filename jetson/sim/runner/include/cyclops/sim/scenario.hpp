#pragma once

// A simulation scenario, as read from YAML: the track and lane, the trucks and where they
// start, the control centre's schedule of target speed and gap, the platoon network's
// quality, faults injected at given times, static obstacles on the road, the duration and the
// outputs. Every key is checked; an error names the file, the key and the reason.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cyclops/common/status.hpp"
#include "cyclops/interfaces/truck_geometry.hpp"
#include "cyclops/perception/roi_mode.hpp"

namespace cyclops {
class ConfigNode;
}
namespace cyclops::truck {
struct TruckStackConfig;
struct TruckPerceptionConfig;
}  // namespace cyclops::truck

namespace cyclops::sim {

// One step of the centre's schedule: from `t_s` the targets move linearly to these values
// over `ramp_s` (0: at once). A missing speed or gap keeps the previous one.
struct ScheduleStep {
  double t_s = 0.0;
  std::optional<double> speed_mps;
  std::optional<double> gap_m;
  double ramp_s = 0.0;
  bool emergency_stop = false;
  bool clear_emergency_stop = false;
};

enum class FaultKind {
  kV2vLoss,       // every V2V message to or from the truck is lost
  kV2vDelay,      // ... delayed by `value` seconds more
  kLinkLoss,      // the Jetson-OpenCR cable is cut
  kJetsonCrash,   // the truck stack stops running (the firmware is on its own)
  kLidarDropout,  // no scans reach perception
  kLaneLoss,      // perception reports no lane
  // On the sensors (perception mode `sensors` only):
  kCameraFreeze,  // the camera repeats the frame it last took
  kCameraBlack,   // every frame black
  kCameraNoise,   // sensor noise of `value` DN, one sigma, added to every frame
  kLidarNoise,    // range noise of `value` metres, one sigma, added to every beam
  // Not a failure but the operator's stop: the centre sends its e-stop (and clears it when the
  // fault ends); `truck` only names whose position starts it.
  kCenterEstop,
};
const char* ToString(FaultKind kind);
// Every fault kind, in declaration order.
const std::vector<FaultKind>& FaultKinds();

// A fault starts at `t_s`, or, with `at_s_m`, at the first moment from `t_s` on that the
// truck's rear axle has come that far along the road (arc length of the reference line,
// counted on from the truck's start without wrapping, so that a closed road's second lap
// reads on beyond its length): the fault campaign puts onsets anywhere on the lap so.
struct FaultSpec {
  FaultKind kind = FaultKind::kV2vLoss;
  std::string truck;
  double t_s = 0.0;
  std::optional<double> at_s_m;
  double duration_s = 0.0;  // 0: until the end
  double value = 0.0;
};

// A static box on the scenario's road, there from `t_s` for `duration_s` (0: to the end): what
// the leader's emergency braking is tested against. With `appear_at_m` it falls into the road
// (from `t_s` on) once the leader's lidar is that far from its near face along the road: a
// sudden obstacle, placed by distance rather than by a time that depends on the speed.
struct ObstacleSpec {
  double s_m = 0.0;        // arc length of its centre along the road's reference line
  double lateral_m = 0.0;  // of its centre from the scenario lane's centre line, left positive
  double length_m = 0.3;   // along the road
  double width_m = 0.2;
  double height_m = 0.2;
  double t_s = 0.0;
  std::optional<double> appear_at_m;
  double duration_s = 0.0;
};

struct NetworkSpec {
  double delay_s = 0.005;
  double jitter_s = 0.002;  // uniform in [0, jitter] on top of the delay
  double loss = 0.0;        // probability per message
};

struct ScenarioTruck {
  std::string name;
  std::uint32_t id = 0;
};

// Where the stacks' lane and trailer estimates come from: the simulator's ground truth at the
// sensors' rates (fast: no images), or the real perception libraries (lane detector, lidar
// tracker, camera health) on rendered frames and simulated scans.
enum class PerceptionMode { kGroundTruth, kSensors };

struct PerceptionSpec {
  PerceptionMode mode = PerceptionMode::kGroundTruth;
  perception::RoiMode roi = perception::RoiMode::kWedge;  // the lane detector's dynamic ROI
  // Camera health gates the lane detector: a frozen or blind camera yields no lane. Off, the
  // detector reads whatever frame it gets, as the original trucks did (the paper's
  // unmitigated camera failure).
  bool camera_health = true;
  // "cyclops" (ours) or "original" (the original implementation's, for the paper's
  // comparisons; roi then picks its row cut, `rows`, or its static ROI, `static`).
  std::string detector = "cyclops";
};

// Each truck's front camera: rendered when perception runs on sensors, or for snapshots alone;
// snapshots save the frames at given times as PNG.
struct CameraSpec {
  bool render = false;
  std::string lens = "wide";  // "wide" (Kannala-Brandt) or "original" (the trucks' Brown fit)
  double noise_dn = 2.0;
  double exposure = 1.0;
  double blur_px = 0.0;
  std::vector<double> snapshots_s;
};

struct Scenario {
  std::string file;  // where it was read from
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  double duration_s = 60.0;
  // Ends the run this long after the last fault and obstacle began (never after duration_s):
  // a campaign run lasts as long as its stop takes to settle, wherever its onset fell.
  std::optional<double> end_after_onsets_s;
  std::string track_file;  // resolved against the scenario's directory
  std::string road;        // empty: the track's first road
  std::string lane = "outer";
  double start_s_m = 0.0;      // the leader's arc length at t = 0
  double initial_gap_m = 1.2;  // each follower's lidar to its predecessor's trailer
  std::vector<ScenarioTruck> trucks;
  double center_period_s = 0.1;
  std::vector<ScheduleStep> schedule;
  NetworkSpec network;
  std::vector<FaultSpec> faults;
  std::vector<ObstacleSpec> obstacles;
  CameraSpec camera;
  PerceptionSpec perception;
  double control_rate_hz = 30.0;  // one control cycle per camera frame
  // V_r^max (YAML `max_speed_mps`): the leader's speed limit and the followers' saturation. A
  // target above it runs at it.
  PlatoonLimits limits;
  // The followers' spacing policy: 0 keeps the commanded gap at every speed (the paper's, the
  // default); h > 0 keeps the commanded gap plus h times the speed (a constant time gap), room
  // for a predecessor that can stop faster than its follower.
  double time_gap_s = 0.0;
  double sample_rate_hz = 20.0;  // rows in the CSV
  bool write_csv = true;
  bool write_json = true;
  bool write_png = true;
  // Every truck's modules' parameters (the `params:` of a truck file); none if null.
  std::shared_ptr<const ConfigNode> params;
  // By truck index, a truck's own `params:`, over the scenario's (null: none; may be shorter
  // than trucks).
  std::vector<std::shared_ptr<const ConfigNode>> truck_params;

  // The scenario's `params:`, then truck `index`'s own, over its stack's and perception's.
  Status ApplyParams(std::size_t index, truck::TruckStackConfig& truck_stack,
                     truck::TruckPerceptionConfig& truck_perception) const;
  // Truck `index`'s geometry: the defaults, under its `params:` geometry section. The
  // simulator's body, sensors and start places are built to it, as the truck's stack is.
  TruckGeometry GeometryOf(std::size_t index) const;

  static Result<Scenario> Load(const std::string& path);
  static Result<Scenario> Parse(const std::string& text, const std::string& name,
                                const std::string& directory);
  // From a document already read (relative paths resolve against `directory`).
  static Result<Scenario> FromConfig(const ConfigNode& root, const std::string& directory);

  // The centre's targets at time t (ramps interpolated), and its e-stop state.
  struct Targets {
    double speed_mps = 0.0;
    double gap_m = 1.2;
    bool emergency_stop = false;
  };
  Targets TargetsAt(double t_s) const;
};

}  // namespace cyclops::sim
