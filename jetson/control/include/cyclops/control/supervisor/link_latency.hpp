#pragma once

// How late a V2V link delivers: the age of each state on arrival (the receiver's clock less
// the sending instant, which the transport gives on the receiver's clock), smoothed. A link
// can deliver every state and still deliver it late (a congested WiFi, a queue somewhere);
// the freshness monitor sees arrivals, not age, and the loss monitor sees gaps. A follower on
// a late link drives on a wider gap; on a stale one (older than a feed-forward is worth) it
// drops the feed-forward too, and plans on what its lidar shows.
//
// Verdicts have hysteresis: late above late_above_s, good again below clear_below_s; stale
// above stale_above_s, no longer once below late_above_s.

#include "cyclops/common/param_spec.hpp"

namespace cyclops::control {

struct LinkLatencyParams {
  double late_above_s = 0.04;  // a few times what the platoon's network takes (5-10 ms)
  double clear_below_s = 0.025;
  double stale_above_s = 0.15;  // four states' worth at 30 Hz: the silence that may be a crash
  double smoothing = 0.2;       // weight of a new sample in the average: about 5 states
};

// Every key of the section `predecessor_latency`, its unit and range (docs/params.md lists them).
const ParamTable<LinkLatencyParams>& LinkLatencyParamTable();

class LinkLatency {
 public:
  explicit LinkLatency(LinkLatencyParams params = {}) : params_(params) {}

  void OnSample(double age_s);

  bool late() const { return late_; }
  bool stale() const { return stale_; }
  // The smoothed age on arrival; 0 before the first state.
  double age_s() const { return age_s_; }
  const LinkLatencyParams& params() const { return params_; }

 private:
  LinkLatencyParams params_;
  bool started_ = false;
  double age_s_ = 0.0;
  bool late_ = false;
  bool stale_ = false;
};

}  // namespace cyclops::control
