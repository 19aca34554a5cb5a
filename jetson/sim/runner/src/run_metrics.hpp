#pragma once

// How a run is judged, from the world's truth and what each truck's program says of itself:
// gaps and lateral errors, lane departures, collisions, mode changes, perception's errors,
// the time series, and at the end each truck's summary and the platoon's string stability.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "cyclops/interfaces/messages.hpp"
#include "cyclops/sim/run_record.hpp"
#include "cyclops/sim/scenario.hpp"
#include "cyclops/sim/world.hpp"
#include "ground_truth.hpp"

namespace cyclops::sim {

// What the report needs of a truck's program; nothing while the truck runs none (crashed, or
// not heard from yet).
struct ProgramView {
  Mode mode = Mode::kSafeStop;
  double reference_mps = 0.0;
  double gap_reference_m = 0.0;
  double steer_rad = std::numeric_limits<double>::quiet_NaN();  // unknown: not on the network
  std::uint32_t faults = 0;
  std::uint32_t cause = 0;
  // Its own estimate of its offset at the rear axle (PlatoonState::lane_offset_m); NaN: none.
  double lane_offset_m = std::numeric_limits<double>::quiet_NaN();
};
using ProgramViews = std::span<const std::optional<ProgramView>>;

class RunMetrics {
 public:
  // How often Measure is called.
  static constexpr double kPeriodS = 0.01;

  // `perception`: the trucks perceive (their perception's errors are measured).
  RunMetrics(const Scenario& scenario, bool perception);

  // Every kPeriodS, after the world's step; `t_s` on the world's clock from the scenario's 0.
  void Measure(double t_s, const World& world, const GroundTruth& truth, ProgramViews views);
  // One row of every truck's time series.
  void AddSamples(double t_s, const World& world, const GroundTruth& truth, ProgramViews views);

  // A camera frame truck `i`'s perception took, the lane it found in it (if any) and whether it
  // judged the camera healthy.
  void OnFrame(std::size_t i, double t_s, bool camera_healthy,
               const std::optional<LaneEstimate>& lane, const GroundTruth& truth);
  // A lidar scan truck `i`'s perception took: how many it rejected for it, and the predecessor
  // it measured (if any).
  void OnScan(std::size_t i, std::uint64_t rejected, const std::optional<TrailerEstimate>& trailer,
              const GroundTruth& truth);

  // The summaries, the ratios and the time series, into `record`.
  void Finish(RunRecord& record);

 private:
  // The intervals in which the centre's targets change (a step or a ramp after t 0), each
  // extended by the settling time.
  std::vector<std::pair<double, double>> Manoeuvres() const;
  bool InManoeuvre(double t_s) const;
  // Tracking errors count from the moment the whole platoon is first up (every stack in
  // NORMAL): before that the trucks stand, waiting for their inputs.
  void NoteReady(double t_s, ProgramViews views);
  void MeasureTruck(std::size_t i, double t_s, bool touching, const World& world,
                    const GroundTruth& truth, const std::optional<ProgramView>& view);

  struct Sums {
    double lateral_sq = 0.0;
    double gap_sq = 0.0;
    double n = 0.0;
    double lateral_n = 0.0;
    double gap_n = 0.0;
    double last_speed = 0.0;
  };
  struct PerceptionSums {
    double lane_sq = 0.0;
    double heading_sq = 0.0;
    double gap_sq = 0.0;
  };
  // Each truck's state between calls.
  struct Truck {
    Sums sums;
    PerceptionSums perception;
    Mode last_mode = Mode::kNormal;
    bool colliding = false;
    bool departed = false;
    bool camera_healthy = true;
    double last_gap_reference_m = 0.0;
  };

  const Scenario& scenario_;
  std::vector<std::pair<double, double>> manoeuvres_;
  bool ready_ = false;
  double startup_s_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<Truck> trucks_;
  std::vector<TruckMetrics> metrics_;
  std::vector<std::vector<Sample>> samples_;
};

}  // namespace cyclops::sim
