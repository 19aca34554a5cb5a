#include "cyclops/sim/fault_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace cyclops::sim {
namespace {

bool Within(double t_s, double from_s, double duration_s) {
  return t_s >= from_s && (duration_s <= 0.0 || t_s < from_s + duration_s);
}

}  // namespace

FaultSchedule::FaultSchedule(const Scenario& scenario, double leader_lidar_forward_m, double lap_m,
                             std::vector<Vec2> obstacle_places)
    : scenario_(scenario),
      leader_lidar_forward_m_(leader_lidar_forward_m),
      lap_m_(lap_m),
      obstacle_places_(std::move(obstacle_places)),
      faults_(scenario.faults.size()),
      obstacles_(scenario.obstacles.size()) {
  needs_progress_ = std::any_of(scenario.faults.begin(), scenario.faults.end(),
                                [](const FaultSpec& f) { return f.at_s_m.has_value(); }) ||
                    std::any_of(scenario.obstacles.begin(), scenario.obstacles.end(),
                                [](const ObstacleSpec& o) { return o.appear_at_m.has_value(); });
  const std::size_t n = scenario.trucks.size();
  state_.isolated.assign(n, false);
  state_.extra_delay_s.assign(n, 0.0);
  state_.link_cut.assign(n, false);
  state_.crashed.assign(n, false);
  state_.lidar_out.assign(n, false);
  state_.lane_out.assign(n, false);
  state_.camera_freeze.assign(n, false);
  state_.camera_black.assign(n, false);
  state_.camera_noise_dn.assign(n, 0.0);
  state_.lidar_noise_m.assign(n, 0.0);
  state_.obstacle_active.assign(scenario.obstacles.size(), false);
}

std::size_t FaultSchedule::IndexOf(const std::string& truck) const {
  for (std::size_t i = 0; i < scenario_.trucks.size(); ++i) {
    if (scenario_.trucks[i].name == truck) {
      return i;
    }
  }
  return 0;  // the loader checked the name
}

double FaultSchedule::Wrap(double s_m) const {
  return lap_m_ > 0.0 ? s_m - lap_m_ * std::floor(s_m / lap_m_) : s_m;
}

bool FaultSchedule::Started(std::size_t k, double t_s, std::span<const TruckProgress> progress) {
  const FaultSpec& f = scenario_.faults[k];
  Pending& p = faults_[k];
  if (!p.began_s) {
    const std::size_t i = IndexOf(f.truck);
    if (t_s < f.t_s || (f.at_s_m && progress[i].s_m < *f.at_s_m)) {
      return false;
    }
    p.began_s = t_s;
    const Vec2 at = progress[i].rear_axle;
    onsets_.push_back({ToString(f.kind), f.truck, t_s, Wrap(progress[i].s_m), at.x_m, at.y_m});
  }
  return Within(t_s, *p.began_s, f.duration_s);
}

bool FaultSchedule::Appeared(std::size_t k, double t_s, std::span<const TruckProgress> progress) {
  const ObstacleSpec& o = scenario_.obstacles[k];
  Pending& p = obstacles_[k];
  if (!p.began_s) {
    const bool near = !o.appear_at_m || progress[0].s_m + leader_lidar_forward_m_ >=
                                            o.s_m - 0.5 * o.length_m - *o.appear_at_m;
    if (t_s < o.t_s || !near) {
      return false;
    }
    p.began_s = t_s;
    const Vec2 at = obstacle_places_[k];
    onsets_.push_back(
        {"obstacle", scenario_.trucks.front().name, t_s, Wrap(o.s_m), at.x_m, at.y_m});
  }
  return Within(t_s, *p.began_s, o.duration_s);
}

const FaultState& FaultSchedule::Update(double t_s, std::span<const TruckProgress> progress) {
  FaultState& s = state_;
  std::fill(s.isolated.begin(), s.isolated.end(), false);
  std::fill(s.extra_delay_s.begin(), s.extra_delay_s.end(), 0.0);
  std::fill(s.link_cut.begin(), s.link_cut.end(), false);
  std::fill(s.crashed.begin(), s.crashed.end(), false);
  std::fill(s.lidar_out.begin(), s.lidar_out.end(), false);
  std::fill(s.lane_out.begin(), s.lane_out.end(), false);
  std::fill(s.camera_freeze.begin(), s.camera_freeze.end(), false);
  std::fill(s.camera_black.begin(), s.camera_black.end(), false);
  std::fill(s.camera_noise_dn.begin(), s.camera_noise_dn.end(), 0.0);
  std::fill(s.lidar_noise_m.begin(), s.lidar_noise_m.end(), 0.0);
  s.center_estop = false;
  for (std::size_t k = 0; k < scenario_.faults.size(); ++k) {
    if (!Started(k, t_s, progress)) {
      continue;
    }
    const FaultSpec& f = scenario_.faults[k];
    const std::size_t i = IndexOf(f.truck);
    switch (f.kind) {
      case FaultKind::kV2vLoss:
        s.isolated[i] = true;
        break;
      case FaultKind::kV2vDelay:
        s.extra_delay_s[i] += f.value;
        break;
      case FaultKind::kLinkLoss:
        s.link_cut[i] = true;
        break;
      case FaultKind::kJetsonCrash:
        s.crashed[i] = true;
        break;
      case FaultKind::kLidarDropout:
        s.lidar_out[i] = true;
        break;
      case FaultKind::kLaneLoss:
        s.lane_out[i] = true;
        break;
      case FaultKind::kCameraFreeze:
        s.camera_freeze[i] = true;
        break;
      case FaultKind::kCameraBlack:
        s.camera_black[i] = true;
        break;
      case FaultKind::kCameraNoise:
        s.camera_noise_dn[i] = std::max(s.camera_noise_dn[i], f.value);
        break;
      case FaultKind::kLidarNoise:
        s.lidar_noise_m[i] = std::max(s.lidar_noise_m[i], f.value);
        break;
      case FaultKind::kCenterEstop:
        s.center_estop = true;
        break;
    }
  }
  for (std::size_t k = 0; k < scenario_.obstacles.size(); ++k) {
    s.obstacle_active[k] = Appeared(k, t_s, progress);
  }
  return s;
}

std::optional<double> FaultSchedule::all_begun_s() const {
  double last = 0.0;
  for (const std::vector<Pending>* list : {&faults_, &obstacles_}) {
    for (const Pending& p : *list) {
      if (!p.began_s) {
        return std::nullopt;
      }
      last = std::max(last, *p.began_s);
    }
  }
  return last;
}

double ArcLengthUnwrapper::Update(double located_s_m) {
  if (lap_m_ <= 0.0) {
    s_m_ = located_s_m;
    return s_m_;
  }
  double step = located_s_m - (s_m_ - lap_m_ * std::floor(s_m_ / lap_m_));
  step -= lap_m_ * std::round(step / lap_m_);
  s_m_ += step;
  return s_m_;
}

}  // namespace cyclops::sim
