#pragma once

// Parameter sweeps over a scenario: a grid (every combination of the listed values) and/or a
// Monte Carlo draw (uniform ranges, from the sweep's own seed), each point one run of the
// scenario with those values in force. Points are numbered, so that the runs can be spread
// over local cores, GNU parallel or a Slurm array and merged into one table afterwards.
//
//   scenario: paper_scenario2.yaml
//   grid:
//     target_gap_m: [0.5, 0.6, 0.8]
//     seed: [1, 2, 3]
//   monte_carlo: {runs: 20, seed: 7, uniform: {network.loss: [0.0, 0.3]}}

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cyclops/sim/run_record.hpp"
#include "cyclops/sim/scenario.hpp"

namespace cyclops::sim {

// The scenario values a sweep may set: seed, duration_s, start_s_m, initial_gap_m,
// network.delay_ms, network.jitter_ms, network.loss, max_speed_mps, and target_speed_mps /
// target_gap_m (a constant target from t 0, replacing the schedule's values for it).
Status ApplyOverride(Scenario& scenario, const std::string& key, double value);
const std::vector<std::string>& OverrideKeys();

struct Sweep {
  using Point = std::vector<std::pair<std::string, double>>;

  std::string file;
  Scenario base;
  std::vector<std::pair<std::string, std::vector<double>>> grid;
  std::size_t monte_carlo_runs = 0;  // 0: grid only
  std::uint64_t monte_carlo_seed = 1;
  std::vector<std::pair<std::string, std::pair<double, double>>> uniform;

  static Result<Sweep> Load(const std::string& path);

  std::size_t size() const;
  // The values of run k (grid values first, then the Monte Carlo draws).
  Point PointAt(std::size_t k) const;
  Result<Scenario> ScenarioAt(std::size_t k) const;
  // The merged table: its header, and the row of one finished run.
  std::string TableHeader() const;
  static std::string TableRow(std::size_t k, const Point& point, const RunRecord& run);
};

}  // namespace cyclops::sim
