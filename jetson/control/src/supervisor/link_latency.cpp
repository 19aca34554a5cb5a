#include "cyclops/control/supervisor/link_latency.hpp"

#include <algorithm>

namespace cyclops::control {

void LinkLatency::OnSample(double age_s) {
  age_s = std::max(age_s, 0.0);
  age_s_ = started_ ? age_s_ + params_.smoothing * (age_s - age_s_) : age_s;
  started_ = true;
  if (age_s_ > params_.late_above_s) {
    late_ = true;
  } else if (age_s_ < params_.clear_below_s) {
    late_ = false;
  }
  if (age_s_ > params_.stale_above_s) {
    stale_ = true;
  } else if (age_s_ < params_.late_above_s) {
    stale_ = false;
  }
}

}  // namespace cyclops::control

namespace cyclops::control {
namespace {

std::optional<ParamError> LinkLatencyParamsRelations(const LinkLatencyParams& p) {
  if (p.clear_below_s > p.late_above_s) {
    return ParamError{"clear_below_s", "must not exceed late_above_s"};
  }
  return std::nullopt;
}

const ParamSpec<LinkLatencyParams> kLinkLatencyParamsRows[] = {
    {"late_above_s", [](LinkLatencyParams& p) -> double& { return p.late_above_s; }, "s", 0.0, 10.0,
     "a mean age beyond this is late", 1.0, ParamBounds::kOpenMin},
    {"clear_below_s", [](LinkLatencyParams& p) -> double& { return p.clear_below_s; }, "s", 0.0,
     10.0, "... and below this on time again (at most late_above_s)"},
    {"stale_above_s", [](LinkLatencyParams& p) -> double& { return p.stale_above_s; }, "s", 0.0,
     60.0, "a silence this long may be a crash", 1.0, ParamBounds::kOpenMin},
    {"smoothing", [](LinkLatencyParams& p) -> double& { return p.smoothing; }, "", 0.0, 1.0,
     "weight of a new sample in the average", 1.0, ParamBounds::kOpenMin},
};

const ParamTable<LinkLatencyParams> kLinkLatencyParamsTable{
    "predecessor_latency", kLinkLatencyParamsRows, LinkLatencyParamsRelations};

}  // namespace

const ParamTable<LinkLatencyParams>& LinkLatencyParamTable() {
  return kLinkLatencyParamsTable;
}

}  // namespace cyclops::control
