#include "cyclops/sim/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <numeric>

#include "cyclops/common/config.hpp"
#include "cyclops/sim/runner.hpp"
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

// A run's figures over its trucks, as the table and the checks use them.
struct RunTotals {
  double gap_rms = 0.0;
  double gap_max = 0.0;
  double min_gap = 0.0;
  double lat_rms = 0.0;
  double lat_max = 0.0;
  std::size_t departures = 0;
  std::size_t collisions = 0;
  double min_gap_fraction = 0.0;
  double final_speed = 0.0;
  double final_lane_use = 0.0;
};

RunTotals Totals(const RunRecord& run) {
  RunTotals t;
  double min_gap = std::numeric_limits<double>::infinity();
  double min_fraction = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < run.trucks.size(); ++i) {
    const TruckMetrics& m = run.trucks[i];
    if (i > 0) {
      t.gap_rms = std::max(t.gap_rms, m.gap_error_rms_m);
      t.gap_max = std::max(t.gap_max, m.gap_error_max_m);
      min_gap = std::min(min_gap, m.min_gap_m);
      min_fraction = std::min(min_fraction, m.min_gap_fraction);
    }
    t.lat_rms = std::max(t.lat_rms, m.lateral_error_rms_m);
    t.lat_max = std::max(t.lat_max, m.lateral_error_max_m);
    t.departures += m.lane_departures_s.size();
    t.collisions += m.collisions_s.size();
    t.final_speed = std::max(t.final_speed, m.final_speed_mps);
    t.final_lane_use = std::max(t.final_lane_use, m.final_lane_use);
  }
  t.min_gap = std::isfinite(min_gap) ? min_gap : 0.0;
  t.min_gap_fraction = std::isfinite(min_fraction) ? min_fraction : 0.0;
  return t;
}

// A case: the base scenario's document with the case's keys in place of its own.
Result<SweepCase> LoadCase(const ConfigNode& node, const ConfigNode& base,
                           const std::string& base_dir) {
  if (!node.node().IsMap()) {
    return Status(StatusCode::kInvalidArgument, node.Where() + ": a case is a mapping");
  }
  SweepCase c;
  YAML::Node doc = YAML::Clone(base.node());
  for (const auto& item : node.node()) {
    const auto key = item.first.as<std::string>();
    if (key == "name") {
      c.name = item.second.as<std::string>();
    } else if (key == "expect") {
      const auto expect = item.second.as<std::string>();
      if (expect == "stop") {
        c.expect = CaseOutcome::kStop;
      } else if (expect == "drive_on") {
        c.expect = CaseOutcome::kDriveOn;
      } else if (expect == "either") {
        c.expect = CaseOutcome::kEither;
      } else {
        return Status(StatusCode::kInvalidArgument,
                      node.Where("expect") + ": '" + expect + "' is not stop, drive_on or either");
      }
    } else {
      doc[key] = YAML::Clone(item.second);
    }
  }
  if (c.name.empty()) {
    return Status(StatusCode::kInvalidArgument, node.Where("name") + ": a case needs a name");
  }
  Result<Scenario> scenario = Scenario::FromConfig(
      ConfigNode(doc, std::make_shared<const std::string>(base.file()), ""), base_dir);
  if (!scenario.ok()) {
    return Status(StatusCode::kInvalidArgument,
                  node.Where() + " (case '" + c.name + "'): " + scenario.status().message());
  }
  c.scenario = std::move(scenario).value();
  return c;
}

}  // namespace

const std::vector<std::string>& OverrideKeys() {
  static const std::vector<std::string> kKeys = {
      "seed",          "duration_s",       "start_s_m",
      "initial_gap_m", "network.delay_ms", "network.jitter_ms",
      "network.loss",  "target_speed_mps", "target_gap_m",
      "max_speed_mps", "shift_s_m",        "time_gap_s"};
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
    if (value < PlatoonLimits::kLowestReferenceMps || value > PlatoonLimits::kHighestReferenceMps) {
      return bad(Number(PlatoonLimits::kLowestReferenceMps) + " to " +
                 Number(PlatoonLimits::kHighestReferenceMps) + " m/s (the firmware's speed limit)");
    }
    s.limits.max_reference_mps = value;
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
  } else if (key == "time_gap_s") {
    if (value < 0.0 || value > 5.0) {
      return bad("0 to 5 s");
    }
    s.time_gap_s = value;
  } else if (key == "shift_s_m") {
    s.start_s_m += value;
    for (FaultSpec& f : s.faults) {
      if (f.at_s_m) {
        *f.at_s_m += value;
      }
    }
    for (ObstacleSpec& o : s.obstacles) {
      o.s_m += value;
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
  std::vector<ConfigNode> case_nodes;
  if (r.Has("cases")) {
    case_nodes = r.Sequence("cases", true);
  }
  if (const auto checks = r.Child("checks", false)) {
    ConfigReader c(*checks);
    SweepChecks k;
    k.lane_departures = static_cast<std::size_t>(c.NumberOr("lane_departures", 0.0, 0.0, 1e6));
    k.collisions = static_cast<std::size_t>(c.NumberOr("collisions", 0.0, 0.0, 1e6));
    k.min_gap_fraction = c.NumberOr("min_gap_fraction", 0.0, 0.0, 1.0);
    k.outcome = c.BoolOr("outcome", false);
    k.standstill_mps = c.NumberOr("standstill_mps", 0.05, 0.0, 1.0);
    k.drive_on_mps = c.NumberOr("drive_on_mps", 0.2, 0.0, 3.0);
    r.Absorb(c.Finish());
    sweep.checks = k;
  }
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
  if (sweep.grid.empty() && sweep.monte_carlo_runs == 0 && case_nodes.empty()) {
    return Status(StatusCode::kInvalidArgument,
                  path + ": a sweep needs cases, a grid or monte_carlo");
  }
  const std::string base =
      (std::filesystem::path(path).parent_path() / scenario).lexically_normal().string();
  Result<ConfigNode> base_root = ConfigNode::Load(base);
  if (!base_root.ok()) {
    return base_root.status();
  }
  const std::string base_dir = std::filesystem::path(base).parent_path().string();
  if (case_nodes.empty()) {
    Result<Scenario> loaded = Scenario::FromConfig(*base_root, base_dir);
    if (!loaded.ok()) {
      return loaded.status();
    }
    sweep.cases.push_back({"", std::move(loaded).value(), CaseOutcome::kStop});
  }
  for (std::size_t c = 0; c < case_nodes.size(); ++c) {
    Result<SweepCase> variant = LoadCase(case_nodes[c], *base_root, base_dir);
    if (!variant.ok()) {
      return variant.status();
    }
    const bool repeated =
        std::any_of(sweep.cases.begin(), sweep.cases.end(),
                    [&](const SweepCase& other) { return other.name == variant->name; });
    if (repeated) {
      return Status(StatusCode::kInvalidArgument,
                    case_nodes[c].Where("name") + ": two cases are named '" + variant->name + "'");
    }
    sweep.cases.push_back(std::move(variant).value());
  }
  // Every point must be a valid scenario whose platoon fits its road: check them all before
  // anything runs.
  PlatoonFit fit;
  for (std::size_t k = 0; k < sweep.size(); ++k) {
    Result<Scenario> s = sweep.ScenarioAt(k);
    Status st = s.ok() ? fit.Check(*s) : s.status();
    if (!st.ok()) {
      return Status(StatusCode::kInvalidArgument,
                    path + ": run " + std::to_string(k) + ": " + st.message());
    }
  }
  return sweep;
}

std::size_t Sweep::points_per_case() const {
  std::size_t n = 1;
  for (const auto& [key, values] : grid) {
    n *= values.size();
  }
  return n * std::max<std::size_t>(monte_carlo_runs, 1);
}

std::size_t Sweep::size() const {
  return cases.size() * points_per_case();
}

const SweepCase& Sweep::CaseAt(std::size_t k) const {
  return cases[k / points_per_case()];
}

Sweep::Point Sweep::PointAt(std::size_t k) const {
  Point point;
  const std::size_t runs = std::max<std::size_t>(monte_carlo_runs, 1);
  k %= points_per_case();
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
  Scenario s = CaseAt(k).scenario;
  for (const auto& [key, value] : PointAt(k)) {
    if (Status st = ApplyOverride(s, key, value); !st.ok()) {
      return st;
    }
  }
  return s;
}

std::vector<std::string> Sweep::Failures(std::size_t k, const RunRecord& run) const {
  std::vector<std::string> why;
  if (!checks) {
    return why;
  }
  const RunTotals t = Totals(run);
  if (t.departures > checks->lane_departures) {
    why.push_back(std::to_string(t.departures) + " lane departures");
  }
  if (t.collisions > checks->collisions) {
    why.push_back(std::to_string(t.collisions) + " collisions");
  }
  for (std::size_t i = 1; i < run.trucks.size(); ++i) {
    const TruckMetrics& m = run.trucks[i];
    if (m.min_gap_fraction < checks->min_gap_fraction) {
      why.push_back(m.name + " gap down to " + Number(100.0 * m.min_gap_fraction) +
                    "% of its reference");
    }
  }
  const CaseOutcome expect = CaseAt(k).expect;
  // A stop is the faulted truck's and its followers': those ahead of it may drive on (a
  // crashed follower cannot ask them to stop, and need not). A fault on no truck in particular
  // (the centre's, an obstacle's) is the leader's.
  std::size_t first = 0;
  if (!run.onsets.empty() && run.onsets.front().kind != ToString(FaultKind::kCenterEstop)) {
    for (std::size_t i = 0; i < run.trucks.size(); ++i) {
      first = run.trucks[i].name == run.onsets.front().truck ? i : first;
    }
  }
  for (std::size_t i = first; i < run.trucks.size() && checks->outcome; ++i) {
    const TruckMetrics& m = run.trucks[i];
    if (expect == CaseOutcome::kStop && m.final_speed_mps >= checks->standstill_mps) {
      why.push_back(m.name + " still rolling at " + Number(m.final_speed_mps) + " m/s");
    } else if (expect == CaseOutcome::kStop && m.final_lane_use > 1.0) {
      why.push_back(m.name + " stopped outside its lane");
    } else if (expect == CaseOutcome::kDriveOn && m.final_speed_mps <= checks->drive_on_mps) {
      why.push_back(m.name + " did not drive on (" + Number(m.final_speed_mps) + " m/s)");
    }
  }
  return why;
}

std::vector<std::size_t> Sweep::Sample(std::size_t count) const {
  const std::size_t per_case = points_per_case();
  count = std::min(count, size());
  // A stride coprime with the points of a case near the golden fraction of them: successive
  // picks of one case land far apart in every grid coordinate.
  std::size_t stride = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::llround(0.6180339887 * static_cast<double>(per_case))));
  while (std::gcd(stride, per_case) != 1) {
    ++stride;
  }
  std::vector<std::size_t> picks;
  std::vector<std::size_t> taken(cases.size(), 0);
  for (std::size_t i = 0; picks.size() < count; ++i) {
    const std::size_t c = i % cases.size();
    if (taken[c] == per_case) {
      continue;
    }
    // Each case starts elsewhere, so that the cases between them cover the grid too.
    const std::size_t g = (c * 7 + taken[c] * stride) % per_case;
    ++taken[c];
    picks.push_back(c * per_case + g);
  }
  std::sort(picks.begin(), picks.end());
  return picks;
}

std::string Sweep::TableHeader() const {
  std::string header = cases.front().name.empty() ? "run" : "run,case";
  for (const auto& [key, value] : PointAt(0)) {
    header += "," + key;
  }
  header +=
      ",gap_error_rms_max_m,gap_error_max_m,min_gap_m,lateral_error_rms_max_m,"
      "lateral_error_max_m,lane_departures,collisions,string_stability_max,real_time_factor,"
      "min_gap_fraction,final_speed_max_mps,final_lane_use_max,onset_t_s,onset_s_m,onset_x_m,"
      "onset_y_m";
  return checks ? header + ",verdict" : header;
}

std::string Sweep::TableRow(std::size_t k, const RunRecord& run) const {
  std::string row = std::to_string(k);
  if (!cases.front().name.empty()) {
    row += "," + CaseAt(k).name;
  }
  for (const auto& [key, value] : PointAt(k)) {
    row += "," + Number(value);
  }
  const RunTotals t = Totals(run);
  double ss = 0.0;
  for (const double r : run.string_stability_ratios) {
    ss = std::max(ss, r);
  }
  for (const double v : {t.gap_rms, t.gap_max, t.min_gap, t.lat_rms, t.lat_max}) {
    row += "," + Number(v);
  }
  row += "," + std::to_string(t.departures) + "," + std::to_string(t.collisions) + "," +
         Number(ss) + "," + Number(run.real_time_factor());
  for (const double v : {t.min_gap_fraction, t.final_speed, t.final_lane_use}) {
    row += "," + Number(v);
  }
  if (run.onsets.empty()) {
    row += ",,,,";
  } else {
    const FaultOnset& o = run.onsets.front();
    for (const double v : {o.t_s, o.s_m, o.x_m, o.y_m}) {
      row += "," + Number(v);
    }
  }
  if (checks) {
    const std::vector<std::string> why = Failures(k, run);
    std::string verdict = why.empty() ? "pass" : "fail:";
    for (std::size_t i = 0; i < why.size(); ++i) {
      verdict += (i == 0 ? " " : "; ") + why[i];
    }
    row += "," + verdict;
  }
  return row;
}

}  // namespace cyclops::sim
