#include "run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cyclops/sim/sim_truck.hpp"

namespace cyclops::sim {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
// A leader's manoeuvre (a change of target speed or gap) is followed for this long after it
// ends when string stability is judged.
constexpr double kManoeuvreSettleS = 8.0;

}  // namespace

RunMetrics::RunMetrics(const Scenario& scenario, bool perception)
    : scenario_(scenario),
      manoeuvres_(Manoeuvres()),
      trucks_(scenario.trucks.size()),
      metrics_(scenario.trucks.size()),
      samples_(scenario.trucks.size()) {
  for (std::size_t i = 0; i < metrics_.size(); ++i) {
    metrics_[i].name = scenario.trucks[i].name;
    metrics_[i].id = scenario.trucks[i].id;
    metrics_[i].min_gap_m = std::numeric_limits<double>::infinity();
    metrics_[i].min_gap_fraction = std::numeric_limits<double>::infinity();
    if (perception) {
      metrics_[i].perception.emplace();
    }
  }
}

std::vector<std::pair<double, double>> RunMetrics::Manoeuvres() const {
  std::vector<std::pair<double, double>> out;
  for (std::size_t k = 1; k < scenario_.schedule.size(); ++k) {
    const ScheduleStep& s = scenario_.schedule[k];
    if (s.speed_mps || s.gap_m) {
      out.emplace_back(s.t_s, s.t_s + s.ramp_s + kManoeuvreSettleS);
    }
  }
  return out;
}

bool RunMetrics::InManoeuvre(double t_s) const {
  return std::any_of(manoeuvres_.begin(), manoeuvres_.end(),
                     [t_s](const auto& m) { return t_s >= m.first && t_s <= m.second; });
}

void RunMetrics::NoteReady(double t_s, ProgramViews views) {
  if (ready_) {
    return;
  }
  ready_ = true;
  for (const std::optional<ProgramView>& view : views) {
    ready_ = ready_ && view && view->mode == Mode::kNormal;
  }
  if (ready_) {
    startup_s_ = t_s;
  }
}

void RunMetrics::Measure(double t_s, const World& world, const GroundTruth& truth,
                         ProgramViews views) {
  std::vector<bool> touching(trucks_.size(), false);
  for (const auto& [a, b] : world.Collisions()) {
    touching[a] = touching[b] = true;
  }
  for (const std::size_t k : world.ObstacleCollisions()) {
    touching[k] = true;
  }
  NoteReady(t_s, views);
  for (std::size_t i = 0; i < trucks_.size(); ++i) {
    MeasureTruck(i, t_s, touching[i], world, truth, views[i]);
  }
}

void RunMetrics::MeasureTruck(std::size_t i, double t_s, bool touching, const World& world,
                              const GroundTruth& truth, const std::optional<ProgramView>& view) {
  TruckMetrics& m = metrics_[i];
  Truck& me = trucks_[i];
  Sums& sum = me.sums;
  const SimTruck& tr = world.truck(i);
  const double lateral = truth.LateralError(tr.state().rear_axle);
  sum.n += 1;
  if (ready_) {
    sum.lateral_sq += lateral * lateral;
    sum.lateral_n += 1;
    m.lateral_error_max_m = std::max(m.lateral_error_max_m, std::fabs(lateral));
  }
  // A wheel over the lane's edge: either axle's centre more than half the lane less half the
  // tractor from the centre line.
  const double front =
      truth.LateralError(tr.state().rear_axle + tr.spec().geometry.wheelbase_m *
                                                    UnitVector(tr.state().tractor_heading_rad));
  const double margin = 0.5 * (truth.lane_width_m() - tr.spec().geometry.tractor_width_m);
  const double lane_use = std::max(std::fabs(lateral), std::fabs(front)) / margin;
  m.final_lane_use = lane_use;
  m.final_speed_mps = static_cast<double>(tr.plant().speed_mps());
  const bool departed = lane_use > 1.0;
  if (departed && !me.departed) {
    m.lane_departures_s.push_back(t_s);
  }
  me.departed = departed;
  if (touching && !me.colliding) {
    m.collisions_s.push_back(t_s);
  }
  me.colliding = touching;
  const double speed = static_cast<double>(tr.plant().speed_mps());
  m.speed_max_mps = std::max(m.speed_max_mps, speed);
  if (sum.n > 1) {
    m.decel_max_mps2 = std::max(m.decel_max_mps2, (sum.last_speed - speed) / kPeriodS);
  }
  sum.last_speed = speed;
  if (i > 0) {
    const double gap = truth.Gap(i);
    m.min_gap_m = std::min(m.min_gap_m, gap);
    if (view && view->gap_reference_m > 0.0) {
      me.last_gap_reference_m = view->gap_reference_m;
    }
    if (me.last_gap_reference_m > 0.0) {
      m.min_gap_fraction = std::min(m.min_gap_fraction, gap / me.last_gap_reference_m);
    }
    if (ready_ && view) {
      const double error = gap - view->gap_reference_m;
      sum.gap_sq += error * error;
      sum.gap_n += 1;
      m.gap_error_max_m = std::max(m.gap_error_max_m, std::fabs(error));
      if (InManoeuvre(t_s)) {
        m.manoeuvre_gap_error_max_m = std::max(m.manoeuvre_gap_error_max_m, std::fabs(error));
      }
    }
  }
  const Mode mode = view ? view->mode : Mode::kSafeStop;
  if (sum.n == 1) {
    me.last_mode = mode;  // where it starts is not a change
  } else if (mode != me.last_mode) {
    m.mode_changes.push_back({t_s, me.last_mode, mode, view ? view->cause : 0u});
    me.last_mode = mode;
  }
}

void RunMetrics::AddSamples(double t_s, const World& world, const GroundTruth& truth,
                            ProgramViews views) {
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const SimTruck& tr = world.truck(i);
    const std::optional<ProgramView>& view = views[i];
    Sample s;
    s.t_s = t_s;
    s.x_m = tr.state().rear_axle.x_m;
    s.y_m = tr.state().rear_axle.y_m;
    s.heading_rad = tr.state().tractor_heading_rad;
    s.trailer_heading_rad = tr.state().trailer_heading_rad;
    s.speed_mps = static_cast<double>(tr.plant().speed_mps());
    s.speed_ref_mps = view ? view->reference_mps : 0.0;
    s.gap_m = i > 0 ? truth.Gap(i) : kNan;
    s.gap_ref_m = i > 0 && view && view->gap_reference_m > 0.0 ? view->gap_reference_m : kNan;
    s.lateral_error_m = truth.LateralError(tr.state().rear_axle);
    s.trailer_lateral_error_m = truth.LateralError(tr.body().TrailerAxle(tr.state()));
    s.lane_offset_estimate_m = view ? view->lane_offset_m : kNan;
    s.steer_cmd_rad = view ? view->steer_rad : 0.0;
    s.steer_rad = static_cast<double>(tr.plant().steering_rad());
    s.mode = view ? view->mode : Mode::kSafeStop;
    s.faults = view ? view->faults : 0u;
    s.in_curve = truth.InCurve(tr.state().rear_axle);
    samples_[i].push_back(s);
  }
}

void RunMetrics::OnFrame(std::size_t i, double t_s, bool camera_healthy,
                         const std::optional<LaneEstimate>& lane, const GroundTruth& truth) {
  PerceptionMetrics& m = *metrics_[i].perception;
  Truck& me = trucks_[i];
  ++m.frames;
  if (!camera_healthy && me.camera_healthy) {
    m.camera_unhealthy_s.push_back(t_s);
  }
  me.camera_healthy = camera_healthy;
  if (!lane) {
    return;
  }
  ++m.lane_valid;
  const LanePoint actual = truth.AtPreview(i);
  me.perception.lane_sq += std::pow(lane->preview_error_m - actual.lateral_error_m, 2);
  me.perception.heading_sq += std::pow(lane->heading_error_rad - actual.heading_error_rad, 2);
}

void RunMetrics::OnScan(std::size_t i, std::uint64_t rejected,
                        const std::optional<TrailerEstimate>& trailer, const GroundTruth& truth) {
  PerceptionMetrics& m = *metrics_[i].perception;
  ++m.scans;
  m.scans_rejected += rejected;
  if (i == 0 || !trailer) {
    return;
  }
  ++m.trailer_measured;
  trucks_[i].perception.gap_sq += std::pow(trailer->gap_m - truth.Gap(i), 2);
}

void RunMetrics::Finish(RunRecord& record) {
  for (std::size_t i = 0; i < metrics_.size(); ++i) {
    TruckMetrics& m = metrics_[i];
    const Sums& sum = trucks_[i].sums;
    m.lateral_error_rms_m = sum.lateral_n > 0 ? std::sqrt(sum.lateral_sq / sum.lateral_n) : 0.0;
    m.gap_error_rms_m = sum.gap_n > 0 ? std::sqrt(sum.gap_sq / sum.gap_n) : 0.0;
    if (i == 0 || !std::isfinite(m.min_gap_fraction)) {
      m.min_gap_fraction = 0.0;
    }
    if (i == 0) {
      m.min_gap_m = 0.0;
    }
    if (m.perception) {
      const PerceptionSums& p = trucks_[i].perception;
      const auto valid = static_cast<double>(m.perception->lane_valid);
      const auto measured = static_cast<double>(m.perception->trailer_measured);
      m.perception->lane_error_rms_m = valid > 0 ? std::sqrt(p.lane_sq / valid) : 0.0;
      m.perception->heading_error_rms_rad = valid > 0 ? std::sqrt(p.heading_sq / valid) : 0.0;
      m.perception->gap_error_rms_m = measured > 0 ? std::sqrt(p.gap_sq / measured) : 0.0;
    }
  }
  const auto ratio = [](double mine, double ahead) { return ahead > 0.0 ? mine / ahead : 0.0; };
  const bool manoeuvres = !manoeuvres_.empty();
  for (std::size_t i = 2; i < metrics_.size(); ++i) {
    const TruckMetrics& ahead = metrics_[i - 1];
    const TruckMetrics& me = metrics_[i];
    record.peak_gap_error_ratios.push_back(ratio(me.gap_error_max_m, ahead.gap_error_max_m));
    record.string_stability_ratios.push_back(
        manoeuvres ? ratio(me.manoeuvre_gap_error_max_m, ahead.manoeuvre_gap_error_max_m)
                   : record.peak_gap_error_ratios.back());
  }
  // The leader's curve intervals in time, from its samples.
  const auto& lv = samples_.front();
  for (std::size_t k = 0; k < lv.size(); ++k) {
    if (lv[k].in_curve && (k == 0 || !lv[k - 1].in_curve)) {
      record.leader_curve_intervals_s.emplace_back(lv[k].t_s, lv.back().t_s);
    } else if (!lv[k].in_curve && k > 0 && lv[k - 1].in_curve) {
      record.leader_curve_intervals_s.back().second = lv[k].t_s;
    }
  }
  record.startup_s = startup_s_;
  record.trucks = std::move(metrics_);
  record.samples = std::move(samples_);
}

}  // namespace cyclops::sim
