#include "cyclops/control/lateral/lane_keeping.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace cyclops::control {
namespace {

// The original detector's lateral scale of the bird's-eye image.
constexpr double kOriginalPixelsPerM = 831.0;
constexpr double kDegPerPxToRadPerM = kOriginalPixelsPerM * std::numbers::pi / 180.0;
constexpr double kScheduleStartMps = 0.65;
constexpr double kScheduleCapMps = 1.2;

struct OriginalGains {
  double k_deg_per_px;
  std::array<double, 5> a;  // K1: v^4 ... v^0
  std::array<double, 5> b;  // K2
};

constexpr std::array<OriginalGains, 3> kOriginal = {{
    {0.15, {0, -0.37169, 1.2602, -1.5161, 0.70696}, {0, -1.7536, 5.0931, -4.9047, 1.6722}},
    {0.15, {0, -0.22027, 0.847, -1.1516, 0.60261}, {0, -1.3982, 4.1189, -4.0208, 1.41}},
    {0.20, {15.382, -57.657, 79.912, -48.716, 11.19}, {9.4969, -37.445, 54.573, -34.897, 8.4135}},
}};

double Quartic(const std::array<double, 5>& c, double v) {
  double y = 0.0;
  for (const double ci : c) {
    y = y * v + ci;
  }
  return y;
}

GainSchedule Schedule(const OriginalGains& g, const std::array<double, 5>& poly) {
  // Constant K up to where the quartic takes over; a short linear blend instead of the
  // original's step at 0.65 m/s.
  std::vector<GainSchedule::Point> points = {{0.0, g.k_deg_per_px * kDegPerPxToRadPerM},
                                             {0.60, g.k_deg_per_px * kDegPerPxToRadPerM}};
  for (int i = 0; i <= 11; ++i) {
    const double v = kScheduleStartMps + 0.05 * i;
    points.push_back({std::min(v, kScheduleCapMps),
                      Quartic(poly, std::min(v, kScheduleCapMps)) * kDegPerPxToRadPerM});
  }
  return GainSchedule::Create(std::move(points)).value();
}

}  // namespace

LaneKeepingParams LaneKeepingParams::OriginalTruck(std::uint32_t truck_id) {
  const OriginalGains& g = kOriginal[truck_id < kOriginal.size() ? truck_id : 1];
  LaneKeepingParams p;
  p.k_rad_per_m = Schedule(g, g.a);
  p.kl_rad_per_m = Schedule(g, g.b);
  return p;
}

LaneKeepingOutput LaneKeeping::Update(double preview_error_m, double heading_error_rad,
                                      double speed_mps, double dt_s) {
  const double e = preview_error_m - params_.lookback_m * std::tan(heading_error_rad);
  const double v = std::max(speed_mps, 0.0);
  const double wanted =
      -params_.k_rad_per_m.At(v) * e - params_.kl_rad_per_m.At(v) * preview_error_m;
  const double limited = std::clamp(wanted, -params_.max_steer_rad, params_.max_steer_rad);
  const double step = params_.max_steer_rate_rad_per_s * std::max(dt_s, 0.0);
  steer_rad_ = std::clamp(limited, steer_rad_ - step, steer_rad_ + step);
  return {steer_rad_, e};
}

}  // namespace cyclops::control

namespace cyclops::control {
namespace {

// The velocity-scheduled gains are per truck (OriginalTruck) and not rows.
const ParamSpec<LaneKeepingParams> kLaneKeepingParamsRows[] = {
    {"lookback_m", [](LaneKeepingParams& p) -> double& { return p.lookback_m; }, "m", 0.0, 5.0,
     "L: the heading error is taken this far behind the preview point"},
    {"max_steer_rad", [](LaneKeepingParams& p) -> double& { return p.max_steer_rad; }, "rad", 0.0,
     1.0, "the steering command is clamped to this", 1.0, ParamBounds::kOpenMin},
    {"max_steer_rate_rad_per_s",
     [](LaneKeepingParams& p) -> double& { return p.max_steer_rate_rad_per_s; }, "rad/s", 0.0,
     100.0, "the steering command moves at most this fast", 1.0, ParamBounds::kOpenMin},
};

const ParamTable<LaneKeepingParams> kLaneKeepingParamsTable{"lane_keeping", kLaneKeepingParamsRows};

}  // namespace

const ParamTable<LaneKeepingParams>& LaneKeepingParamTable() {
  return kLaneKeepingParamsTable;
}

}  // namespace cyclops::control
