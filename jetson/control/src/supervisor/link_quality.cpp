#include "cyclops/control/supervisor/link_quality.hpp"

#include <algorithm>

namespace cyclops::control {

LinkQuality::LinkQuality(LinkQualityParams params, double outage_s)
    : params_(params),
      outage_s_(outage_s),
      received_(std::max<std::uint32_t>(params.window_samples, 1), false) {}

void LinkQuality::Reset() {
  std::fill(received_.begin(), received_.end(), false);
  started_ = false;
  newest_ = 0;
  span_ = 0;
  missing_ = 0;
  last_t_s_ = 0.0;
  lossy_ = false;
}

void LinkQuality::Start(std::uint32_t sequence, double t_s) {
  Reset();
  started_ = true;
  newest_ = sequence;
  span_ = 1;
  received_[Slot(sequence)] = true;
  last_t_s_ = t_s;
}

void LinkQuality::Advance(std::uint32_t sequence) {
  const auto window = static_cast<std::uint32_t>(received_.size());
  const std::uint32_t step = sequence - newest_;
  for (std::uint32_t i = 1; i <= step; ++i) {
    const std::size_t slot = Slot(newest_ + i);
    if (span_ == window) {
      // The oldest number leaves the window, and its loss with it.
      if (!received_[slot]) {
        --missing_;
      }
    } else {
      ++span_;
    }
    const bool arrived = i == step;
    received_[slot] = arrived;
    if (!arrived) {
      ++missing_;
    }
  }
  newest_ = sequence;
}

void LinkQuality::OnSample(std::uint32_t sequence, double t_s) {
  if (!started_ || t_s - last_t_s_ > outage_s_) {
    Start(sequence, t_s);
    return;
  }
  last_t_s_ = std::max(last_t_s_, t_s);
  const auto window = static_cast<std::uint32_t>(received_.size());
  if (sequence > newest_) {
    if (sequence - newest_ > window) {
      Start(sequence, t_s);  // no sender skips a whole window between two fresh states
      return;
    }
    Advance(sequence);
  } else {
    const std::uint32_t age = newest_ - sequence;
    if (age >= window) {
      Start(sequence, t_s);  // far below anything in the window: the sender restarted
      return;
    }
    // A late state fills its hole; a duplicate, or one from before the window, changes nothing.
    if (age < span_ && !received_[Slot(sequence)]) {
      received_[Slot(sequence)] = true;
      --missing_;
    }
  }

  if (span_ >= params_.min_samples) {
    const double loss = loss_fraction();
    if (!lossy_ && loss > params_.lossy_above) {
      lossy_ = true;
    } else if (lossy_ && loss < params_.clear_below) {
      lossy_ = false;
    }
  }
}

double LinkQuality::loss_fraction() const {
  return span_ == 0 ? 0.0 : static_cast<double>(missing_) / static_cast<double>(span_);
}

}  // namespace cyclops::control

namespace cyclops::control {
namespace {

std::optional<ParamError> LinkQualityParamsRelations(const LinkQualityParams& p) {
  if (p.min_samples > p.window_samples) {
    return ParamError{"min_samples", "must not exceed window_samples"};
  }
  if (p.clear_below > p.lossy_above) {
    return ParamError{"clear_below", "must not exceed lossy_above"};
  }
  return std::nullopt;
}

const ParamSpec<LinkQualityParams> kLinkQualityParamsRows[] = {
    {"window_samples", [](LinkQualityParams& p) -> std::uint32_t& { return p.window_samples; }, "",
     1.0, 100000.0, "sequence numbers the loss rate is taken over"},
    {"min_samples", [](LinkQualityParams& p) -> std::uint32_t& { return p.min_samples; }, "", 1.0,
     100000.0, "no verdict before the window spans this many (at most window_samples)"},
    {"lossy_above", [](LinkQualityParams& p) -> double& { return p.lossy_above; }, "", 0.0, 1.0,
     "loss fraction that makes the link lossy"},
    {"clear_below", [](LinkQualityParams& p) -> double& { return p.clear_below; }, "", 0.0, 1.0,
     "loss fraction that makes it good again (at most lossy_above)"},
};

const ParamTable<LinkQualityParams> kLinkQualityParamsTable{
    "predecessor_link", kLinkQualityParamsRows, LinkQualityParamsRelations};

}  // namespace

const ParamTable<LinkQualityParams>& LinkQualityParamTable() {
  return kLinkQualityParamsTable;
}

}  // namespace cyclops::control
