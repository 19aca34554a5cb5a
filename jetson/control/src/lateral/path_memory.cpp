#include "cyclops/control/lateral/path_memory.hpp"

#include <algorithm>
#include <cmath>

namespace cyclops::control {
namespace {

// How far past the last point the path is carried on as an arc.
constexpr double kExtrapolateM = 3.0;

}  // namespace

PathMemory::Pose PathMemory::Moved(const Pose& from, double distance_m, double curvature_per_m) {
  Pose to = from;
  const double turn = curvature_per_m * distance_m;
  if (std::fabs(turn) < 1e-9) {
    to.x_m += distance_m * std::cos(from.heading_rad);
    to.y_m += distance_m * std::sin(from.heading_rad);
  } else {
    // The exact arc.
    to.x_m += (std::sin(from.heading_rad + turn) - std::sin(from.heading_rad)) / curvature_per_m;
    to.y_m += (std::cos(from.heading_rad) - std::cos(from.heading_rad + turn)) / curvature_per_m;
  }
  to.heading_rad += turn;
  return to;
}

void PathMemory::Advance(double distance_m, double steer_rad) {
  pose_ = Moved(pose_, distance_m, std::tan(steer_rad) / wheelbase_m_);
  const double c = std::cos(pose_.heading_rad);
  const double s = std::sin(pose_.heading_rad);
  while (!points_.empty() &&
         c * (points_.front().x_m - pose_.x_m) + s * (points_.front().y_m - pose_.y_m) <
             -params_.keep_behind_m) {
    points_.pop_front();
  }
}

void PathMemory::OnLane(double preview_m, double preview_error_m, double heading_error_rad,
                        double curvature_per_m, double t_s, double behind_m) {
  // Where the truck was when the frame was taken: back along its present curvature.
  const Pose seen = behind_m > 0.0 ? Moved(pose_, -behind_m, 0.0) : pose_;
  // The preview point, and the path `preview_error_m` to its right across the path's normal.
  const double path_heading = seen.heading_rad - heading_error_rad;
  const double px = seen.x_m + preview_m * std::cos(seen.heading_rad);
  const double py = seen.y_m + preview_m * std::sin(seen.heading_rad);
  const Point p{px + preview_error_m * std::sin(path_heading),
                py - preview_error_m * std::cos(path_heading), path_heading, curvature_per_m, t_s};
  if (!points_.empty() &&
      std::hypot(p.x_m - points_.back().x_m, p.y_m - points_.back().y_m) < params_.spacing_m) {
    points_.back().curvature_per_m = p.curvature_per_m;  // the newest view of how it bends
    return;
  }
  points_.push_back(p);
}

void PathMemory::ForgetSince(double t_s) {
  while (!points_.empty() && points_.back().t_s > t_s) {
    points_.pop_back();
  }
}

bool PathMemory::known() const {
  if (points_.empty()) {
    return false;
  }
  const Point& last = points_.back();
  return std::cos(pose_.heading_rad) * (last.x_m - pose_.x_m) +
             std::sin(pose_.heading_rad) * (last.y_m - pose_.y_m) >
         0.0;
}

std::optional<double> PathMemory::OffsetHere() const {
  const double c = std::cos(pose_.heading_rad);
  const double s = std::sin(pose_.heading_rad);
  for (std::size_t k = 1; k < points_.size(); ++k) {
    const Point& a = points_[k - 1];
    const Point& b = points_[k];
    const double ahead_a = c * (a.x_m - pose_.x_m) + s * (a.y_m - pose_.y_m);
    const double ahead_b = c * (b.x_m - pose_.x_m) + s * (b.y_m - pose_.y_m);
    if (ahead_a > 0.0 || ahead_b < 0.0 || ahead_b - ahead_a < 1e-9) {
      continue;
    }
    const double left_a = -s * (a.x_m - pose_.x_m) + c * (a.y_m - pose_.y_m);
    const double left_b = -s * (b.x_m - pose_.x_m) + c * (b.y_m - pose_.y_m);
    const double path_left = left_a + (left_b - left_a) * (-ahead_a) / (ahead_b - ahead_a);
    // The path is `path_left` to the axle's left across the truck; across the path, the axle
    // is that times the cosine of the angle between them.
    const double path_heading = std::atan2(b.y_m - a.y_m, b.x_m - a.x_m);
    return -path_left * std::cos(pose_.heading_rad - path_heading);
  }
  return std::nullopt;
}

double PathMemory::SteerFrom(const Pose& pose) const {
  if (points_.empty()) {
    return 0.0;
  }
  const double c = std::cos(pose.heading_rad);
  const double s = std::sin(pose.heading_rad);
  const auto local = [&](double x, double y, double& ahead, double& left) {
    ahead = c * (x - pose.x_m) + s * (y - pose.y_m);
    left = -s * (x - pose.x_m) + c * (y - pose.y_m);
  };
  const double l = params_.lookahead_m;
  double ahead = 0.0;
  double left = 0.0;
  bool found = false;
  for (const Point& p : points_) {
    local(p.x_m, p.y_m, ahead, left);
    if (ahead > 0.0 && std::hypot(ahead, left) >= l) {
      found = true;
      break;
    }
  }
  if (!found) {
    // On along the last point's arc until it is far enough.
    const Point& last = points_.back();
    Pose along{last.x_m, last.y_m, last.heading_rad};
    const auto steps = static_cast<int>(std::ceil(kExtrapolateM / params_.rollout_step_m));
    for (int i = 0; i < steps; ++i) {
      along = Moved(along, params_.rollout_step_m, last.curvature_per_m);
      local(along.x_m, along.y_m, ahead, left);
      if (ahead > 0.0 && std::hypot(ahead, left) >= l) {
        break;
      }
    }
  }
  const double distance = std::max(std::hypot(ahead, left), 1e-6);
  const double sin_alpha = left / distance;
  const double steer = std::atan(2.0 * wheelbase_m_ * sin_alpha / distance);
  return std::clamp(steer, -params_.max_steer_rad, params_.max_steer_rad);
}

double PathMemory::Steer() const {
  return SteerFrom(pose_);
}

std::vector<double> PathMemory::StopPath() const {
  std::vector<double> plan;
  if (!known()) {
    return plan;
  }
  Pose pose = pose_;
  double wheel_m = 0.0;
  double steer = SteerFrom(pose);
  for (std::size_t k = 1; k <= params_.plan_points; ++k) {
    const double until = static_cast<double>(k) * params_.plan_step_m;
    while (wheel_m < until) {
      pose = Moved(pose, params_.rollout_step_m, std::tan(steer) / wheelbase_m_);
      // The encoder is on a front wheel, which rolls 1/cos(steering) times the rear axle.
      wheel_m += params_.rollout_step_m / std::cos(steer);
      steer = SteerFrom(pose);
    }
    plan.push_back(steer);
  }
  return plan;
}

}  // namespace cyclops::control

namespace cyclops::control {
namespace {

// The wheelbase is the truck's geometry, not a row.
const ParamSpec<PathMemoryParams> kPathMemoryParamsRows[] = {
    {"lookahead_m", [](PathMemoryParams& p) -> double& { return p.lookahead_m; }, "m", 0.0, 5.0,
     "pure pursuit lookahead along the remembered path", 1.0, ParamBounds::kOpenMin},
    {"max_steer_rad", [](PathMemoryParams& p) -> double& { return p.max_steer_rad; }, "rad", 0.0,
     1.0, "the steering command is clamped to this", 1.0, ParamBounds::kOpenMin},
    {"spacing_m", [](PathMemoryParams& p) -> double& { return p.spacing_m; }, "m", 0.0, 1.0,
     "a point closer than this to the last adds nothing", 1.0, ParamBounds::kOpenMin},
    {"keep_behind_m", [](PathMemoryParams& p) -> double& { return p.keep_behind_m; }, "m", 0.0,
     10.0, "points this far behind the rear axle are forgotten"},
    {"plan_step_m", [](PathMemoryParams& p) -> double& { return p.plan_step_m; }, "m", 0.0, 2.0,
     "the stop path's spacing, in wheel distance", 1.0, ParamBounds::kOpenMin},
    {"plan_points", [](PathMemoryParams& p) -> std::size_t& { return p.plan_points; }, "", 1.0,
     1000.0, "the stop path's points"},
    {"rollout_step_m", [](PathMemoryParams& p) -> double& { return p.rollout_step_m; }, "m", 0.0,
     1.0, "the rollout's integration step", 1.0, ParamBounds::kOpenMin},
};

const ParamTable<PathMemoryParams> kPathMemoryParamsTable{"path_memory", kPathMemoryParamsRows};

}  // namespace

const ParamTable<PathMemoryParams>& PathMemoryParamTable() {
  return kPathMemoryParamsTable;
}

}  // namespace cyclops::control
