#include "cyclops/sim/runner.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>

#include "cyclops/sim/world.hpp"
#include "lockstep_run.hpp"
#include "truck_setup.hpp"

namespace cyclops::sim {

Status CheckServable(const Scenario& scenario) {
  for (const FaultSpec& f : scenario.faults) {
    if (f.kind == FaultKind::kV2vLoss || f.kind == FaultKind::kV2vDelay ||
        f.kind == FaultKind::kJetsonCrash) {
      return Status(StatusCode::kInvalidArgument,
                    scenario.file + ": faults: " + f.truck +
                        ": a served run cannot inject V2V or Jetson faults (the network and the "
                        "processes are outside it: scripts/distributed-sim.sh injects loss and "
                        "blackouts)");
    }
  }
  return Status::Ok();
}

Result<TruckProgramSpec> ProgramSpecFor(const Scenario& scenario, std::size_t index) {
  TruckProgramSpec spec;
  spec.stack = truck::TruckStackConfig::ForTruck(scenario.trucks[index].id);
  // The truck ahead in the scenario, whatever the ids.
  spec.stack.predecessor_id = index > 0 ? scenario.trucks[index - 1].id : spec.stack.truck_id;
  spec.stack.limits = scenario.limits;
  spec.stack.gap.time_gap_s = scenario.time_gap_s;
  TruckSpec truck = TruckSpec::ForTruck(scenario.trucks[index].id, scenario.trucks[index].name);
  truck.geometry = scenario.GeometryOf(index);
  spec.stack.geometry = truck.geometry;
  if (scenario.camera.render && scenario.perception.mode == PerceptionMode::kSensors) {
    spec.perception = PerceptionOf(scenario, CameraConfigFor(scenario, index), truck, index == 0);
  }
  // Without perception the perception sections are read for their errors only.
  truck::TruckPerceptionConfig unused;
  if (Status s =
          scenario.ApplyParams(index, spec.stack, spec.perception ? *spec.perception : unused);
      !s.ok()) {
    return s;
  }
  return spec;
}

std::string RecordingPath(const std::string& dir, const std::string& truck_name) {
  return (std::filesystem::path(dir) / (truck_name + ".cyrec")).string();
}

void KeepImageWorkOnTheCallingThread() {
  cv::setNumThreads(0);
}

namespace {

struct RoadAndLane {
  const Road* road = nullptr;
  const Lane* lane = nullptr;
};

Result<RoadAndLane> FindRoadAndLane(const Scenario& scenario, const Track& track) {
  const std::string road_id = scenario.road.empty() ? track.roads().front().id() : scenario.road;
  const Road* road = track.FindRoad(road_id);
  if (road == nullptr) {
    return Status(StatusCode::kInvalidArgument,
                  scenario.file + ": road: the track has no road '" + road_id + "'");
  }
  const Lane* lane = road->FindLane(scenario.lane);
  if (lane == nullptr) {
    return Status(StatusCode::kInvalidArgument, scenario.file + ": lane: road '" + road_id +
                                                    "' has no lane '" + scenario.lane + "'");
  }
  return RoadAndLane{road, lane};
}

std::string Metres(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f m", v);
  return buffer;
}

Status CheckFits(const Scenario& scenario, const Road& road) {
  const std::vector<double> starts = StartArcLengths(scenario);
  const TruckGeometry lead = scenario.GeometryOf(0);
  const TruckGeometry tail = scenario.GeometryOf(scenario.trucks.size() - 1);
  const double nose_m = starts.front() + lead.wheelbase_m + lead.tractor_front_m;
  const double tail_m =
      starts.back() - (tail.trailer_length_m + tail.hitch_offset_m + tail.trailer_rear_m);
  const double length_m = nose_m - tail_m;
  const std::string platoon = std::to_string(scenario.trucks.size()) + " trucks at a " +
                              Metres(scenario.initial_gap_m) + " gap are " + Metres(length_m) +
                              " long";
  if (road.closed()) {
    if (length_m + scenario.initial_gap_m > road.length_m()) {
      return Status(StatusCode::kInvalidArgument, scenario.file + ": trucks: " + platoon +
                                                      ", and with the gap to the leader " +
                                                      "do not fit the " + Metres(road.length_m()) +
                                                      " lap of road '" + road.id() + "'");
    }
  } else if (tail_m < 0.0 || nose_m > road.length_m()) {
    return Status(StatusCode::kInvalidArgument,
                  scenario.file + ": start_s_m: " + platoon + " and reach from " + Metres(tail_m) +
                      " to " + Metres(nose_m) + " along road '" + road.id() +
                      "', which runs from 0 to " + Metres(road.length_m()));
  }
  return Status::Ok();
}

}  // namespace

Status PlatoonFit::Check(const Scenario& scenario) {
  auto it = tracks_.find(scenario.track_file);
  if (it == tracks_.end()) {
    Result<Track> track = Track::Load(scenario.track_file);
    if (!track.ok()) {
      return track.status();
    }
    it = tracks_.emplace(scenario.track_file, std::move(track).value()).first;
  }
  Result<RoadAndLane> found = FindRoadAndLane(scenario, it->second);
  if (!found.ok()) {
    return found.status();
  }
  return CheckFits(scenario, *found->road);
}

Result<RunRecord> RunScenario(const Scenario& scenario, const RunOptions& options) {
  Result<Track> track = Track::Load(scenario.track_file);
  if (!track.ok()) {
    return track.status();
  }
  // The road and lane live in the world's copy of the track; find them there once it exists.
  Result<RoadAndLane> found = FindRoadAndLane(scenario, *track);
  if (!found.ok()) {
    return found.status();
  }
  const Road* road = found->road;
  const Lane* lane = found->lane;
  if (Status fits = CheckFits(scenario, *road); !fits.ok()) {
    return fits;
  }
  // Copies: the world takes the track by value.
  const Road road_copy = *road;
  const Lane lane_copy = *lane;
  LockstepRun run(scenario, std::move(track).value(), road_copy, lane_copy, options);
  if (!run.status().ok()) {
    return run.status();
  }
  RunRecord record = run.Execute(options);
  if (!run.status().ok()) {
    return run.status();  // a recording that could not be written
  }
  return record;
}

double FarFloorFrom(const CameraConfig& camera) {
  const perception::BirdsEyeCalibration view;  // as PerceptionOf leaves it
  return std::hypot(view.far_m - camera.mount.forward_m, view.half_width_m) + 0.3;
}

}  // namespace cyclops::sim
