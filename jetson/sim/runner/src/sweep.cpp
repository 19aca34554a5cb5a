#include "cyclops/sim/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "cyclops/common/config.hpp"
#include "cyclops/truck/truck_stack.hpp"

namespace cyclops::sim {
namespace {

std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Draw `d` of Monte Carlo run `m`: a pure function of the seed, so any machine computes any
// run's values without the others.
double Uniform01(std::uint64_t seed, std::size_t m, std::size_t d) {
  const std::uint64_t z = Mix(seed * 0x9E3779B97F4A7C15ull + Mix(m * 1000003u + d + 1));
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

}  // namespace

const std::vector<std::string>& OverrideKeys() {
  static const std::vector<std::string> kKeys = {
      "seed",          "duration_s",       "start_s_m",
      "initial_gap_m", "network.delay_ms", "network.jitter_ms",
      "network.loss",  "target_speed_mps", "target_gap_m",
      "max_speed_mps"};
  return kKeys;
}

Status ApplyOverride(Scenario& s, const std::string& key, double value) {
  const auto bad = [&](const std::string& why) {
    return Status(StatusCode::kInvalidArgument, key + " = " + Number(value) + ": " + why);
  };
  if (!std::isfinite(value)) {
    return bad("not a number");
  }
  if (key == "seed") {
    if (value < 0.0 || value != std::floor(value)) {
      return bad("a seed is a whole number >= 0");
    }
    s.seed = static_cast<std::uint64_t>(value);
  } else if (key == "duration_s") {
    if (value <= 0.0) {
      return bad("must be positive");
    }
    s.duration_s = value;
  } else if (key == "start_s_m") {
    s.start_s_m = value;
  } else if (key == "initial_gap_m") {
    if (value < 0.2) {
      return bad("at least 0.2 m");
    }
    s.initial_gap_m = value;
  } else if (key == "network.delay_ms" || key == "network.jitter_ms") {
    if (value < 0.0) {
      return bad("cannot be negative");
    }
    (key == "network.delay_ms" ? s.network.delay_s : s.network.jitter_s) = value * 1e-3;
  } else if (key == "max_speed_mps") {
    if (value < truck::TruckStackConfig::kLowestSpeedLimitMps ||
        value > truck::TruckStackConfig::kHighestSpeedLimitMps) {
      return bad(Number(truck::TruckStackConfig::kLowestSpeedLimitMps) + " to " +
                 Number(truck::TruckStackConfig::kHighestSpeedLimitMps) +
                 " m/s (the firmware's speed limit)");
    }
    s.max_speed_mps = value;
  } else if (key == "network.loss") {
    if (value < 0.0 || value > 1.0) {
      return bad("a probability, 0 to 1");
    }
    s.network.loss = value;
  } else if (key == "target_speed_mps" || key == "target_gap_m") {
    const bool speed = key == "target_speed_mps";
    if (value < 0.0 || (!speed && value < 0.2)) {
      return bad(speed ? "cannot be negative" : "at least 0.2 m");
    }
    for (ScheduleStep& step : s.schedule) {
      (speed ? step.speed_mps : step.gap_m).reset();
    }
    (speed ? s.schedule.front().speed_mps : s.schedule.front().gap_m) = value;
    if (!speed) {
      s.initial_gap_m = value;  // start in place rather than with a transient
    }
  } else {
    return bad("not a parameter a sweep can set");
  }
  return Status::Ok();
}

Result<Sweep> Sweep::Load(const std::string& path) {
  Result<ConfigNode> root = ConfigNode::Load(path);
  if (!root.ok()) {
    return root.status();
  }
  Sweep sweep;
  sweep.file = path;
  ConfigReader r(*root);
  const std::string scenario = r.String("scenario");
  const auto& keys = OverrideKeys();
  const auto known = [&](const std::string& key) {
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  };
  if (const auto grid = r.Child("grid", false)) {
    if (!grid->node().IsMap()) {
      r.Fail("grid", "expected a mapping of parameter: [values]");
    } else {
      for (const auto& item : grid->node()) {
        const auto key = item.first.as<std::string>();
        std::vector<double> values;
        try {
          values = item.second.as<std::vector<double>>();
        } catch (const YAML::Exception&) {
          r.Fail("grid." + key, "expected a list of numbers");
        }
        if (!known(key)) {
          r.Fail("grid." + key, "not a parameter a sweep can set");
        } else if (values.empty()) {
          r.Fail("grid." + key, "no values");
        }
        sweep.grid.emplace_back(key, values);
      }
    }
  }
  if (const auto mc = r.Child("monte_carlo", false)) {
    ConfigReader m(*mc);
    sweep.monte_carlo_runs = static_cast<std::size_t>(m.Number("runs", 1.0, 1e6));
    sweep.monte_carlo_seed = static_cast<std::uint64_t>(m.NumberOr("seed", 1.0, 0.0, 4e9));
    if (const auto uniform = m.Child("uniform", true); uniform && uniform->node().IsMap()) {
      for (const auto& item : uniform->node()) {
        const auto key = item.first.as<std::string>();
        std::vector<double> range;
        try {
          range = item.second.as<std::vector<double>>();
        } catch (const YAML::Exception&) {
        }
        if (!known(key)) {
          m.Fail("uniform." + key, "not a parameter a sweep can set");
        } else if (range.size() != 2 || !(range[0] <= range[1])) {
          m.Fail("uniform." + key, "expected [low, high]");
        } else {
          sweep.uniform.emplace_back(key, std::make_pair(range[0], range[1]));
        }
      }
    }
    r.Absorb(m.Finish());
  }
  if (const Status s = r.Finish(); !s.ok()) {
    return s;
  }
  if (sweep.grid.empty() && sweep.monte_carlo_runs == 0) {
    return Status(StatusCode::kInvalidArgument, path + ": a sweep needs a grid or monte_carlo");
  }
  const std::filesystem::path base = std::filesystem::path(path).parent_path() / scenario;
  Result<Scenario> loaded = Scenario::Load(base.lexically_normal().string());
  if (!loaded.ok()) {
    return loaded.status();
  }
  sweep.base = std::move(loaded).value();
  // Every point must be a valid scenario: check them all before anything runs.
  for (std::size_t k = 0; k < sweep.size(); ++k) {
    if (Result<Scenario> s = sweep.ScenarioAt(k); !s.ok()) {
      return Status(StatusCode::kInvalidArgument,
                    path + ": run " + std::to_string(k) + ": " + s.status().message());
    }
  }
  return sweep;
}

std::size_t Sweep::size() const {
  std::size_t n = 1;
  for (const auto& [key, values] : grid) {
    n *= values.size();
  }
  return n * std::max<std::size_t>(monte_carlo_runs, 1);
}

Sweep::Point Sweep::PointAt(std::size_t k) const {
  Point point;
  const std::size_t runs = std::max<std::size_t>(monte_carlo_runs, 1);
  const std::size_t m = k % runs;
  std::size_t g = k / runs;
  // The last grid parameter varies fastest.
  std::vector<std::pair<std::string, double>> grid_values(grid.size());
  for (std::size_t p = grid.size(); p-- > 0;) {
    const auto& values = grid[p].second;
    grid_values[p] = {grid[p].first, values[g % values.size()]};
    g /= values.size();
  }
  point = grid_values;
  if (monte_carlo_runs > 0) {
    for (std::size_t d = 0; d < uniform.size(); ++d) {
      const auto& [key, range] = uniform[d];
      point.emplace_back(
          key, range.first + (range.second - range.first) * Uniform01(monte_carlo_seed, m, d));
    }
  }
  return point;
}

Result<Scenario> Sweep::ScenarioAt(std::size_t k) const {
  Scenario s = base;
  for (const auto& [key, value] : PointAt(k)) {
    if (Status st = ApplyOverride(s, key, value); !st.ok()) {
      return st;
    }
  }
  return s;
}

std::string Sweep::TableHeader() const {
  std::string header = "run";
  for (const auto& [key, value] : PointAt(0)) {
    header += "," + key;
  }
  return header +
         ",gap_error_rms_max_m,gap_error_max_m,min_gap_m,lateral_error_rms_max_m,"
         "lateral_error_max_m,lane_departures,collisions,string_stability_max,real_time_factor";
}

std::string Sweep::TableRow(std::size_t k, const Point& point, const RunRecord& run) {
  std::string row = std::to_string(k);
  for (const auto& [key, value] : point) {
    row += "," + Number(value);
  }
  double gap_rms = 0.0;
  double gap_max = 0.0;
  double min_gap = std::numeric_limits<double>::infinity();
  double lat_rms = 0.0;
  double lat_max = 0.0;
  std::size_t departures = 0;
  std::size_t collisions = 0;
  for (std::size_t i = 0; i < run.trucks.size(); ++i) {
    const TruckMetrics& m = run.trucks[i];
    if (i > 0) {
      gap_rms = std::max(gap_rms, m.gap_error_rms_m);
      gap_max = std::max(gap_max, m.gap_error_max_m);
      min_gap = std::min(min_gap, m.min_gap_m);
    }
    lat_rms = std::max(lat_rms, m.lateral_error_rms_m);
    lat_max = std::max(lat_max, m.lateral_error_max_m);
    departures += m.lane_departures_s.size();
    collisions += m.collisions_s.size();
  }
  double ss = 0.0;
  for (const double r : run.string_stability_ratios) {
    ss = std::max(ss, r);
  }
  for (const double v :
       {gap_rms, gap_max, std::isfinite(min_gap) ? min_gap : 0.0, lat_rms, lat_max}) {
    row += "," + Number(v);
  }
  row += "," + std::to_string(departures) + "," + std::to_string(collisions) + "," + Number(ss) +
         "," + Number(run.real_time_factor());
  return row;
}

}  // namespace cyclops::sim
