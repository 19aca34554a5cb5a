#include "cyclops/sim/scenario.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <set>
#include <utility>

#include "cyclops/common/config.hpp"
#include "cyclops/truck/params_loader.hpp"
#include "cyclops/truck/truck_perception.hpp"
#include "cyclops/truck/truck_stack.hpp"

namespace cyclops::sim {
namespace {

constexpr std::array<std::pair<FaultKind, const char*>, 11> kFaultNames = {{
    {FaultKind::kV2vLoss, "v2v_loss"},
    {FaultKind::kV2vDelay, "v2v_delay"},
    {FaultKind::kLinkLoss, "link_loss"},
    {FaultKind::kJetsonCrash, "jetson_crash"},
    {FaultKind::kLidarDropout, "lidar_dropout"},
    {FaultKind::kLaneLoss, "lane_loss"},
    {FaultKind::kCameraFreeze, "camera_freeze"},
    {FaultKind::kCameraBlack, "camera_black"},
    {FaultKind::kCameraNoise, "camera_noise"},
    {FaultKind::kLidarNoise, "lidar_noise"},
    {FaultKind::kCenterEstop, "center_estop"},
}};

bool ActsOnSensors(FaultKind kind) {
  return kind == FaultKind::kCameraFreeze || kind == FaultKind::kCameraBlack ||
         kind == FaultKind::kCameraNoise || kind == FaultKind::kLidarNoise;
}

ScheduleStep ReadStep(ConfigReader& r) {
  ScheduleStep s;
  s.t_s = r.Number("t_s", 0.0, 1e6);
  s.speed_mps = r.OptionalNumber("speed_mps", 0.0, 3.0);
  s.gap_m = r.OptionalNumber("gap_m", 0.2, 20.0);
  s.ramp_s = r.NumberOr("ramp_s", 0.0, 0.0, 1e6);
  s.emergency_stop = r.BoolOr("emergency_stop", false);
  s.clear_emergency_stop = r.BoolOr("clear_emergency_stop", false);
  if (s.emergency_stop && s.clear_emergency_stop) {
    r.Fail("clear_emergency_stop", "a step cannot both stop and clear");
  }
  return s;
}

FaultSpec ReadFault(ConfigReader& r, const std::set<std::string>& trucks,
                    const std::string& leader) {
  FaultSpec f;
  const std::string kind = r.String("kind");
  const auto it = std::find_if(kFaultNames.begin(), kFaultNames.end(),
                               [&](const auto& p) { return kind == p.second; });
  if (it != kFaultNames.end()) {
    f.kind = it->first;
  } else {
    std::string known;
    for (const auto& [k, name] : kFaultNames) {
      known += (known.empty() ? "" : ", ") + std::string(name);
    }
    r.Fail("kind", "unknown fault '" + kind + "' (known: " + known + ")");
  }
  // The centre's e-stop is the platoon's; its truck, the leader unless named, only places it.
  f.truck = f.kind == FaultKind::kCenterEstop ? r.OptionalString("truck").value_or(leader)
                                              : r.String("truck");
  if (r.ok() && trucks.count(f.truck) == 0) {
    r.Fail("truck", "no truck named '" + f.truck + "' in this scenario");
  }
  f.at_s_m = r.OptionalNumber("at_s_m", -1e5, 1e5);
  f.t_s = f.at_s_m ? r.NumberOr("t_s", 0.0, 0.0, 1e6) : r.Number("t_s", 0.0, 1e6);
  f.duration_s = r.NumberOr("duration_s", 0.0, 0.0, 1e6);
  if (f.kind == FaultKind::kV2vDelay) {
    f.value = r.Number("delay_s", 0.0, 10.0);
  } else if (f.kind == FaultKind::kCameraNoise) {
    f.value = r.NumberOr("noise_dn", 40.0, 0.0, 255.0);
  } else if (f.kind == FaultKind::kLidarNoise) {
    f.value = r.NumberOr("noise_m", 0.05, 0.0, 10.0);
  }
  return f;
}

// A size of zero would give the lidar a box it cannot hit and the camera one it cannot draw,
// so a typo must not pass as a valid (invisible) obstacle.
double ReadSize(ConfigReader& r, const std::string& key, double fallback) {
  const double v = r.NumberOr(key, fallback, 0.0, 10.0);
  if (r.ok() && !(v > 0.0)) {
    r.Fail(key, "must be greater than 0");
  }
  return v;
}

ObstacleSpec ReadObstacle(ConfigReader& r) {
  ObstacleSpec o;
  o.s_m = r.Number("s_m", 0.0, 1e5);
  o.lateral_m = r.NumberOr("lateral_m", 0.0, -10.0, 10.0);
  o.length_m = ReadSize(r, "length_m", 0.3);
  o.width_m = ReadSize(r, "width_m", 0.2);
  o.height_m = ReadSize(r, "height_m", 0.2);
  o.t_s = r.NumberOr("t_s", 0.0, 0.0, 1e6);
  o.appear_at_m = r.OptionalNumber("appear_at_m", 0.0, 100.0);
  o.duration_s = r.NumberOr("duration_s", 0.0, 0.0, 1e6);
  return o;
}

}  // namespace

const std::vector<FaultKind>& FaultKinds() {
  static const std::vector<FaultKind> kKinds = [] {
    std::vector<FaultKind> kinds;
    kinds.reserve(std::size(kFaultNames));
    for (const auto& [kind, name] : kFaultNames) {
      kinds.push_back(kind);
    }
    return kinds;
  }();
  return kKinds;
}

const char* ToString(FaultKind kind) {
  for (const auto& [k, name] : kFaultNames) {
    if (k == kind) {
      return name;
    }
  }
  return "?";
}

Result<Scenario> Scenario::FromConfig(const ConfigNode& root, const std::string& directory) {
  Scenario sc;
  sc.file = root.file();
  ConfigReader r(root);
  sc.name = r.String("name");
  sc.description = r.OptionalString("description").value_or("");
  sc.seed = static_cast<std::uint64_t>(r.NumberOr("seed", 1.0, 0.0, 4294967295.0));
  sc.duration_s = r.Number("duration_s", 0.1, 86400.0);
  sc.end_after_onsets_s = r.OptionalNumber("end_after_onsets_s", 0.1, 86400.0);
  const std::string track = r.String("track");
  sc.track_file = std::filesystem::path(track).is_absolute()
                      ? track
                      : (std::filesystem::path(directory) / track).lexically_normal().string();
  sc.road = r.OptionalString("road").value_or("");
  sc.lane = r.OptionalString("lane").value_or("outer");
  sc.start_s_m = r.NumberOr("start_s_m", 0.0, 0.0, 1e5);
  sc.initial_gap_m = r.NumberOr("initial_gap_m", 1.2, 0.2, 20.0);
  sc.control_rate_hz = r.NumberOr("control_rate_hz", 30.0, 5.0, 200.0);
  sc.limits.max_reference_mps =
      r.NumberOr("max_speed_mps", sc.limits.max_reference_mps, PlatoonLimits::kLowestReferenceMps,
                 PlatoonLimits::kHighestReferenceMps);
  sc.time_gap_s = r.NumberOr("time_gap_s", 0.0, 0.0, 5.0);

  std::set<std::string> names;
  std::set<std::uint32_t> ids;
  for (const ConfigNode& node : r.Sequence("trucks", true)) {
    ConfigReader t(node);
    ScenarioTruck truck;
    truck.name = t.String("name");
    truck.id = static_cast<std::uint32_t>(t.Number("id", 0.0, 255.0));
    if (const auto params = t.Child("params", false)) {
      sc.truck_params.resize(sc.trucks.size() + 1);
      sc.truck_params.back() = std::make_shared<const ConfigNode>(*params);
    }
    if (t.ok() && !names.insert(truck.name).second) {
      t.Fail("name", "two trucks are named '" + truck.name + "'");
    }
    if (t.ok() && !ids.insert(truck.id).second) {
      t.Fail("id", "two trucks have id " + std::to_string(truck.id));
    }
    r.Absorb(t.Finish());
    sc.trucks.push_back(truck);
  }
  if (r.ok() && sc.trucks.empty()) {
    r.Fail("trucks", "a scenario needs at least one truck");
  }
  if (r.ok() && sc.trucks.front().id != 0) {
    r.Fail("trucks", "the first truck leads the platoon and must have id 0");
  }

  if (const auto center = r.Child("center", true)) {
    ConfigReader c(*center);
    sc.center_period_s = c.NumberOr("period_s", 0.1, 0.01, 10.0);
    double last_t = -1.0;
    for (const ConfigNode& node : c.Sequence("schedule", true)) {
      ConfigReader st(node);
      ScheduleStep step = ReadStep(st);
      if (st.ok() && !(step.t_s > last_t)) {
        st.Fail("t_s", "schedule steps must be in increasing time");
      }
      last_t = step.t_s;
      c.Absorb(st.Finish());
      sc.schedule.push_back(step);
    }
    if (c.ok() && (sc.schedule.empty() || sc.schedule.front().t_s != 0.0 ||
                   !sc.schedule.front().speed_mps || !sc.schedule.front().gap_m)) {
      c.Fail("schedule", "the first step must be at t_s 0 and give both speed_mps and gap_m");
    }
    r.Absorb(c.Finish());
  }

  if (const auto network = r.Child("network", false)) {
    ConfigReader n(*network);
    sc.network.delay_s = n.NumberOr("delay_ms", 5.0, 0.0, 10000.0) * 1e-3;
    sc.network.jitter_s = n.NumberOr("jitter_ms", 2.0, 0.0, 10000.0) * 1e-3;
    sc.network.loss = n.NumberOr("loss", 0.0, 0.0, 1.0);
    r.Absorb(n.Finish());
  }

  for (const ConfigNode& node : r.Sequence("faults", false)) {
    ConfigReader f(node);
    sc.faults.push_back(ReadFault(f, names, sc.trucks.empty() ? "" : sc.trucks.front().name));
    r.Absorb(f.Finish());
  }

  for (const ConfigNode& node : r.Sequence("obstacles", false)) {
    ConfigReader o(node);
    sc.obstacles.push_back(ReadObstacle(o));
    r.Absorb(o.Finish());
  }

  if (const auto camera = r.Child("camera", false)) {
    ConfigReader c(*camera);
    sc.camera.render = c.BoolOr("render", false);
    sc.camera.lens = c.OptionalString("lens").value_or("wide");
    if (c.ok() && sc.camera.lens != "wide" && sc.camera.lens != "original") {
      c.Fail("lens", "'" + sc.camera.lens + "' is not a lens (wide or original)");
    }
    sc.camera.noise_dn = c.NumberOr("noise_dn", 2.0, 0.0, 100.0);
    sc.camera.exposure = c.NumberOr("exposure", 1.0, 0.01, 100.0);
    sc.camera.blur_px = c.NumberOr("blur_px", 0.0, 0.0, 20.0);
    if (c.Has("snapshots_s")) {
      for (const ConfigNode& node : c.Sequence("snapshots_s", true)) {
        try {
          sc.camera.snapshots_s.push_back(node.node().as<double>());
        } catch (const YAML::Exception&) {
          c.Fail("snapshots_s", "expected times in seconds");
        }
      }
    }
    r.Absorb(c.Finish());
  }

  if (const auto perception = r.Child("perception", false)) {
    ConfigReader p(*perception);
    const std::string mode = p.OptionalString("mode").value_or("ground_truth");
    if (mode == "sensors") {
      sc.perception.mode = PerceptionMode::kSensors;
      sc.camera.render = true;
    } else if (mode != "ground_truth") {
      p.Fail("mode", "'" + mode + "' is not ground_truth or sensors");
    }
    if (const auto roi = p.OptionalString("roi")) {
      if (const Result<perception::RoiMode> parsed = perception::ParseRoiMode(*roi); parsed.ok()) {
        sc.perception.roi = *parsed;
      } else {
        p.Fail("roi", parsed.status().message());
      }
    }
    sc.perception.camera_health = p.BoolOr("camera_health", true);
    sc.perception.detector = p.OptionalString("detector").value_or("cyclops");
    if (p.ok() && sc.perception.detector != "cyclops" && sc.perception.detector != "original") {
      p.Fail("detector", "'" + sc.perception.detector + "' is not cyclops or original");
    }
    if (p.ok() && sc.perception.detector == "original" &&
        sc.perception.roi == perception::RoiMode::kWedge) {
      p.Fail("roi", "the original detector has no wedge: rows or static");
    }
    r.Absorb(p.Finish());
  }
  for (std::size_t i = 0; i < sc.faults.size() && r.ok(); ++i) {
    if (ActsOnSensors(sc.faults[i].kind) && sc.perception.mode != PerceptionMode::kSensors) {
      r.Fail("faults", std::string("fault ") + std::to_string(i) + " (" +
                           ToString(sc.faults[i].kind) +
                           ") acts on the sensors' data: it needs perception: {mode: sensors}");
    }
  }

  if (const auto params = r.Child("params", false)) {
    sc.params = std::make_shared<const ConfigNode>(*params);
  }
  // Refused here, not when a truck starts: each truck's parameters over its defaults.
  for (std::size_t i = 0; i < sc.trucks.size() && r.ok(); ++i) {
    truck::TruckStackConfig stack = truck::TruckStackConfig::ForTruck(sc.trucks[i].id);
    truck::TruckPerceptionConfig perception;
    if (i == 0) {
      perception.obstacle_path.emplace();
    }
    r.Absorb(sc.ApplyParams(i, stack, perception));
  }

  if (const auto outputs = r.Child("outputs", false)) {
    ConfigReader o(*outputs);
    sc.sample_rate_hz = o.NumberOr("sample_rate_hz", 20.0, 1.0, 1000.0);
    sc.write_csv = o.BoolOr("csv", true);
    sc.write_json = o.BoolOr("json", true);
    sc.write_png = o.BoolOr("png", true);
    r.Absorb(o.Finish());
  }
  if (const Status s = r.Finish(); !s.ok()) {
    return s;
  }
  return sc;
}

Result<Scenario> Scenario::Load(const std::string& path) {
  Result<ConfigNode> root = ConfigNode::Load(path);
  if (!root.ok()) {
    return root.status();
  }
  return FromConfig(*root, std::filesystem::path(path).parent_path().string());
}

Result<Scenario> Scenario::Parse(const std::string& text, const std::string& name,
                                 const std::string& directory) {
  Result<ConfigNode> root = ConfigNode::Parse(text, name);
  if (!root.ok()) {
    return root.status();
  }
  return FromConfig(*root, directory);
}

namespace {

// One target through the schedule: each step ramps from the value in force when it starts to
// its own, and a later step for the same target takes over from wherever the ramp had got to.
double Evaluate(const std::vector<ScheduleStep>& schedule, double t_s,
                std::optional<double> ScheduleStep::*target) {
  double value = 0.0;
  for (std::size_t i = 0; i < schedule.size() && schedule[i].t_s <= t_s; ++i) {
    const ScheduleStep& step = schedule[i];
    if (!(step.*target)) {
      continue;
    }
    double until = t_s;
    for (std::size_t j = i + 1; j < schedule.size() && schedule[j].t_s <= t_s; ++j) {
      if (schedule[j].*target) {
        until = schedule[j].t_s;
        break;
      }
    }
    const double f =
        step.ramp_s > 0.0 ? std::clamp((until - step.t_s) / step.ramp_s, 0.0, 1.0) : 1.0;
    value += f * (*(step.*target) - value);
  }
  return value;
}

}  // namespace

Scenario::Targets Scenario::TargetsAt(double t_s) const {
  Targets out;
  out.speed_mps = Evaluate(schedule, t_s, &ScheduleStep::speed_mps);
  out.gap_m = Evaluate(schedule, t_s, &ScheduleStep::gap_m);
  for (const ScheduleStep& step : schedule) {
    if (step.t_s > t_s) {
      break;
    }
    if (step.emergency_stop) {
      out.emergency_stop = true;
    } else if (step.clear_emergency_stop) {
      out.emergency_stop = false;
    }
  }
  return out;
}

Status Scenario::ApplyParams(std::size_t index, truck::TruckStackConfig& truck_stack,
                             truck::TruckPerceptionConfig& truck_perception) const {
  if (params) {
    if (Status s = truck::LoadModuleParams(*params, truck_stack, truck_perception); !s.ok()) {
      return s;
    }
  }
  if (index < truck_params.size() && truck_params[index]) {
    return truck::LoadModuleParams(*truck_params[index], truck_stack, truck_perception);
  }
  return Status::Ok();
}

TruckGeometry Scenario::GeometryOf(std::size_t index) const {
  truck::TruckStackConfig truck_stack;
  truck::TruckPerceptionConfig truck_perception;
  // Load refused a scenario whose params do not apply, so this cannot fail here.
  (void)ApplyParams(index, truck_stack, truck_perception);
  return truck_stack.geometry;
}

}  // namespace cyclops::sim
