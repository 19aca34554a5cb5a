#pragma once

// When a scenario's faults and obstacles act: at their times, or where a truck has got to on
// the road (FaultSpec::at_s_m, ObstacleSpec::appear_at_m), so that a campaign can put an onset
// anywhere on the lap at any speed. The runner asks every step what is in force and applies it;
// the schedule records where and when each fault and obstacle began, for the report's map.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cyclops/common/geometry.hpp"
#include "cyclops/sim/run_record.hpp"
#include "cyclops/sim/scenario.hpp"

namespace cyclops::sim {

// What is in force at one instant, per truck (indexed as the scenario's trucks).
struct FaultState {
  std::vector<bool> isolated;  // V2V cut
  std::vector<double> extra_delay_s;
  std::vector<bool> link_cut;
  std::vector<bool> crashed;
  std::vector<bool> lidar_out;
  std::vector<bool> lane_out;
  std::vector<bool> camera_freeze;
  std::vector<bool> camera_black;
  std::vector<double> camera_noise_dn;
  std::vector<double> lidar_noise_m;
  bool center_estop = false;
  std::vector<bool> obstacle_active;  // indexed as the scenario's obstacles
};

// Where each truck is along the road: arc length of its rear axle, counted on from its start
// without wrapping (a closed road's second lap reads beyond its length).
struct TruckProgress {
  double s_m = 0.0;
  Vec2 rear_axle;
};

class FaultSchedule {
 public:
  // `leader_lidar_forward_m`: where the leader's lidar sits ahead of its rear axle (a sudden
  // obstacle appears at a distance from it). `obstacle_places`: each obstacle's centre.
  FaultSchedule(const Scenario& scenario, double leader_lidar_forward_m, double lap_m,
                std::vector<Vec2> obstacle_places);

  // The state at `t_s`, with every truck where `progress` says.
  const FaultState& Update(double t_s, std::span<const TruckProgress> progress);

  // Whether a fault or obstacle waits on a truck's position (then the caller must pass real
  // progress; otherwise any will do).
  const FaultState& state() const { return state_; }
  bool needs_progress() const { return needs_progress_; }
  // Every fault's and obstacle's onset so far, in the order they began.
  const std::vector<FaultOnset>& onsets() const { return onsets_; }
  // When the last fault or obstacle began, once every one has; nullopt while one is pending.
  std::optional<double> all_begun_s() const;

 private:
  struct Pending {
    std::optional<double> began_s;
  };
  bool Started(std::size_t k, double t_s, std::span<const TruckProgress> progress);
  bool Appeared(std::size_t k, double t_s, std::span<const TruckProgress> progress);
  std::size_t IndexOf(const std::string& truck) const;
  double Wrap(double s_m) const;

  const Scenario& scenario_;
  double leader_lidar_forward_m_;
  double lap_m_;
  std::vector<Vec2> obstacle_places_;
  std::vector<Pending> faults_;
  std::vector<Pending> obstacles_;
  bool needs_progress_ = false;
  FaultState state_;
  std::vector<FaultOnset> onsets_;
};

// Follows one truck's arc length along a road from located positions, unwrapping a closed
// road's lap.
class ArcLengthUnwrapper {
 public:
  ArcLengthUnwrapper(double start_s_m, double lap_m) : s_m_(start_s_m), lap_m_(lap_m) {}
  // `located_s_m`: the road's arc length of the truck's position now (wrapped on a closed
  // road). Moves of less than half a lap are taken as the truck's own.
  double Update(double located_s_m);
  double s_m() const { return s_m_; }

 private:
  double s_m_;
  double lap_m_;  // 0 on an open road
};

}  // namespace cyclops::sim
