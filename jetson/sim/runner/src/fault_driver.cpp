#include "fault_driver.hpp"

#include "cyclops/sim/sim_truck.hpp"
#include "truck_setup.hpp"

namespace cyclops::sim {
namespace {

double LapOf(const Road& road) {
  return road.closed() ? road.length_m() : 0.0;
}

std::vector<ArcLengthUnwrapper> Unwrappers(const Scenario& scenario, const Road& road) {
  std::vector<ArcLengthUnwrapper> out;
  out.reserve(scenario.trucks.size());
  for (const double s : StartArcLengths(scenario)) {
    out.emplace_back(s, LapOf(road));
  }
  return out;
}

}  // namespace

FaultDriver::FaultDriver(const Scenario& scenario, const Road& road, const Lane& lane)
    : road_(road),
      schedule_(scenario, scenario.GeometryOf(0).lidar_forward_m, LapOf(road),
                ObstaclePlaces(scenario, road, lane)),
      progress_(scenario.trucks.size()),
      unwrappers_(Unwrappers(scenario, road)),
      crashed_(scenario.trucks.size(), false),
      changes_(scenario.trucks.size(), ProcessChange::kNone) {}

void FaultDriver::TrackProgress(const World& world) {
  for (std::size_t i = 0; i < progress_.size(); ++i) {
    const Vec2 rear = world.truck(i).state().rear_axle;
    progress_[i].rear_axle = rear;
    if (schedule_.needs_progress()) {
      progress_[i].s_m = unwrappers_[i].Update(road_.Locate(rear).s_m);
    }
  }
}

const std::vector<ProcessChange>& FaultDriver::Step(double t_s, World& world,
                                                    PlatoonNetwork& network) {
  TrackProgress(world);
  const FaultState& f = schedule_.Update(t_s, progress_);
  for (std::size_t k = 0; k < f.obstacle_active.size(); ++k) {
    world.SetObstacleActive(k, f.obstacle_active[k]);
  }
  for (std::size_t i = 0; i < changes_.size(); ++i) {
    network.SetIsolated(i, f.isolated[i]);
    network.SetExtraDelay(i, f.extra_delay_s[i]);
    world.truck(i).pipe().set_connected(!f.link_cut[i]);
    changes_[i] = f.crashed[i] && !crashed_[i]   ? ProcessChange::kCrashed
                  : !f.crashed[i] && crashed_[i] ? ProcessChange::kRestarted
                                                 : ProcessChange::kNone;
    crashed_[i] = f.crashed[i];
  }
  return changes_;
}

}  // namespace cyclops::sim
