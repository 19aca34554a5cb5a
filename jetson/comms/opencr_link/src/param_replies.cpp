#include "cyclops/comms/param_replies.hpp"

#include <chrono>

namespace cyclops::comms {
namespace {

// How long one poll waits for bytes: short, so that `between` runs often.
constexpr std::chrono::milliseconds kPollWait{2};

}  // namespace

ParamReplies::ParamReplies(std::uint32_t request_id, TimePoint sent, double timeout_s,
                           std::size_t expected)
    : request_id_(request_id), sent_(sent), timeout_s_(timeout_s), expected_(expected) {}

std::size_t ParamReplies::Collect(OpencrLink& link) {
  const std::vector<cyclops_link_ParamValue> fresh = link.TakeParamValues(request_id_);
  values_.insert(values_.end(), fresh.begin(), fresh.end());
  return fresh.size();
}

bool AwaitParamReplies(OpencrLink& link, const Clock& clock, ParamReplies& replies,
                       const std::function<bool()>& between) {
  replies.Collect(link);
  while (!replies.complete() && !replies.Expired(clock.Now())) {
    link.Poll(kPollWait);
    if (between && !between()) {
      break;
    }
    replies.Collect(link);
  }
  return replies.complete();
}

}  // namespace cyclops::comms
