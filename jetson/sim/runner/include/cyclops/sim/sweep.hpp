#pragma once

// Parameter sweeps over a scenario: cases (variants of the scenario, each replacing some of its
// top-level keys: its faults, its obstacles), a grid (every combination of the listed values)
// and/or a Monte Carlo draw (uniform ranges, from the sweep's own seed), each point one run of
// a case with those values in force. Points are numbered, so that the runs can be spread over
// local cores, GNU parallel or a Slurm array and merged into one table afterwards. With
// `checks`, every run is judged: the fault campaign's pass criteria.
//
//   scenario: paper_scenario2.yaml
//   cases:
//     - {name: jetson_crash/FV1, faults: [{kind: jetson_crash, truck: FV1, at_s_m: 12}]}
//     - {name: obstacle/beside, expect: drive_on, obstacles: [{s_m: 16, lateral_m: 0.35}]}
//   grid:
//     shift_s_m: [0, 2, 4]
//     target_gap_m: [0.5, 0.6, 0.8]
//   monte_carlo: {runs: 20, seed: 7, uniform: {network.loss: [0.0, 0.3]}}
//   checks: {lane_departures: 0, collisions: 0, min_gap_fraction: 0.4, outcome: true}

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cyclops/sim/run_record.hpp"
#include "cyclops/sim/scenario.hpp"

namespace cyclops::sim {

// The scenario values a sweep may set: seed, duration_s, start_s_m, initial_gap_m,
// network.delay_ms, network.jitter_ms, network.loss, max_speed_mps, target_speed_mps /
// target_gap_m (a constant target from t 0, replacing the schedule's values for it), and
// shift_s_m (moves the whole scenario along the road: the start, every fault placed by
// position and every obstacle), and time_gap_s (the followers' spacing policy).
Status ApplyOverride(Scenario& scenario, const std::string& key, double value);
const std::vector<std::string>& OverrideKeys();

// What a case must end in, where the sweep checks.
enum class CaseOutcome {
  kStop,     // the faulted truck and every one behind it standing in its lane (the trucks ahead
             // of a faulted follower may drive on: nothing asks them to stop)
  kDriveOn,  // those trucks still driving: the fault must not stop the platoon
  kEither,   // a stop or driving on are both safe answers (noise, a lossy link)
};

// One variant of the sweep's scenario.
struct SweepCase {
  std::string name;  // empty for a sweep without cases
  Scenario scenario;
  CaseOutcome expect = CaseOutcome::kStop;
};

// What every run of a sweep must show, where the sweep asks (`checks`).
struct SweepChecks {
  std::size_t lane_departures = 0;  // at most, over all trucks
  std::size_t collisions = 0;
  double min_gap_fraction = 0.0;  // each follower's smallest gap over its reference, at least
  // The case's outcome: at the end every truck of a stop stands (below standstill_mps) inside
  // its lane, every truck of a case that drives on is faster than drive_on_mps.
  bool outcome = false;
  double standstill_mps = 0.05;
  double drive_on_mps = 0.2;
};

struct Sweep {
  using Point = std::vector<std::pair<std::string, double>>;

  std::string file;
  std::vector<SweepCase> cases;  // at least one: the scenario itself when the file lists none
  std::vector<std::pair<std::string, std::vector<double>>> grid;
  std::size_t monte_carlo_runs = 0;  // 0: grid only
  std::uint64_t monte_carlo_seed = 1;
  std::vector<std::pair<std::string, std::pair<double, double>>> uniform;
  std::optional<SweepChecks> checks;

  static Result<Sweep> Load(const std::string& path);

  std::size_t size() const;
  // Runs per case: the grid's combinations times the Monte Carlo draws.
  std::size_t points_per_case() const;
  // Run k's case (cases vary slowest).
  const SweepCase& CaseAt(std::size_t k) const;
  // The values of run k (grid values first, then the Monte Carlo draws).
  Point PointAt(std::size_t k) const;
  Result<Scenario> ScenarioAt(std::size_t k) const;
  // Why run k fails the checks, one reason each; empty when it passes or nothing is checked.
  std::vector<std::string> Failures(std::size_t k, const RunRecord& run) const;
  // `count` runs spread over the sweep: every case in turn, and within each case points drawn
  // with a stride that visits every grid value, so a sample of the fault campaign covers every
  // kind, speed, gap and onset region. Deterministic; ascending; no repeats.
  std::vector<std::size_t> Sample(std::size_t count) const;
  // The merged table: its header, and the row of one finished run.
  std::string TableHeader() const;
  std::string TableRow(std::size_t k, const RunRecord& run) const;
};

}  // namespace cyclops::sim
