#pragma once

// Waiting for the firmware's answer to a parameter request. The link keeps each ParamValue
// under the request id it carries, and a caller takes only its own: the truck program, a tool
// and a calibration sweep on one link never take each other's replies.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "cyclops/common/clock.hpp"
#include "cyclops/comms/opencr_link.hpp"

namespace cyclops::comms {

// The replies to one request (a ParamGet, ParamSet or ParamSave), sent at `sent`: `expected`
// of them (one, or one per parameter for a ParamGet of all), due within `timeout_s`. Does not
// poll the link itself, so that a state machine stepped by a simulator can use it; a blocking
// caller uses AwaitParamReplies.
class ParamReplies {
 public:
  ParamReplies(std::uint32_t request_id, TimePoint sent, double timeout_s,
               std::size_t expected = 1);

  // Takes this request's replies that the link has received; returns how many were new.
  std::size_t Collect(OpencrLink& link);

  std::uint32_t request_id() const { return request_id_; }
  const std::vector<cyclops_link_ParamValue>& values() const { return values_; }
  bool complete() const { return values_.size() >= expected_; }
  // The timeout has passed since the request was sent (complete or not).
  bool Expired(TimePoint now) const { return ToSeconds(now - sent_) > timeout_s_; }

 private:
  std::uint32_t request_id_;
  TimePoint sent_;
  double timeout_s_;
  std::size_t expected_;
  std::vector<cyclops_link_ParamValue> values_;
};

// Polls `link` until `replies` is complete or expired by `clock`. `between` runs after each
// poll (printing the firmware's logs, stepping a simulated firmware); its false gives up early
// (Ctrl-C). Returns complete().
bool AwaitParamReplies(OpencrLink& link, const Clock& clock, ParamReplies& replies,
                       const std::function<bool()>& between = {});

}  // namespace cyclops::comms
