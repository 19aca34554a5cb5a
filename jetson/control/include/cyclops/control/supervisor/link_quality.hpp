#pragma once

// The loss rate of a V2V link, estimated from the sequence numbers of the states that arrive.
// The freshness monitor only sees silence: a predecessor heard every few cycles is fresh, yet
// its feed-forward comes in jerks and any silence longer than usual may be the start of an
// outage. This monitor sees the loss itself, so that a follower on a bad link can say so and
// drive on the conservative side.
//
// Loss is missing over expected sequence numbers in a window of the last `window_samples`.
// What it does not count as loss:
//   - an outage, a silence longer than the freshness timeout: the freshness monitor already
//     reports it, and counting its missing numbers would keep the link "lossy" for a whole
//     window after it is back. The window starts afresh after one.
//   - duplicates and late (reordered) arrivals: a late state fills its hole in the window.
//   - a sender's restart (a number far below the newest) or a jump far beyond the window:
//     the numbers are from a new sequence, and the window starts afresh.
// The verdict has hysteresis, so that a loss rate near the threshold does not make the mode
// flicker.

#include <cstdint>
#include <vector>

#include "cyclops/common/param_spec.hpp"

namespace cyclops::control {

struct LinkQualityParams {
  // About 2 s of states at 30 Hz: long enough for a loss rate, short enough to clear soon
  // after the link is good again.
  std::uint32_t window_samples = 64;
  // No verdict before the window spans this many numbers: a few losses right after a start
  // are no rate.
  std::uint32_t min_samples = 30;
  double lossy_above = 0.10;  // loss fraction that makes the link lossy
  double clear_below = 0.05;  // loss fraction that makes it good again
};

// Every key of the section `predecessor_link`, its unit and range (docs/params.md lists them).
const ParamTable<LinkQualityParams>& LinkQualityParamTable();

class LinkQuality {
 public:
  // `outage_s`: a silence longer than this is an outage (the freshness timeout), not loss.
  LinkQuality(LinkQualityParams params, double outage_s);

  // One state arrived, with its sender's sequence number, at the receiver's time `t_s`.
  void OnSample(std::uint32_t sequence, double t_s);
  void Reset();

  bool lossy() const { return lossy_; }
  // Missing over expected in the window; 0 while the window is empty.
  double loss_fraction() const;
  std::uint32_t expected() const { return span_; }
  std::uint32_t missing() const { return missing_; }
  const LinkQualityParams& params() const { return params_; }

 private:
  void Start(std::uint32_t sequence, double t_s);
  void Advance(std::uint32_t sequence);
  std::size_t Slot(std::uint32_t sequence) const { return sequence % received_.size(); }

  LinkQualityParams params_;
  double outage_s_;
  // One slot per sequence number in the window, indexed by number modulo the window.
  std::vector<bool> received_;
  bool started_ = false;
  std::uint32_t newest_ = 0;
  std::uint32_t span_ = 0;  // numbers in the window, newest_ and those before it
  std::uint32_t missing_ = 0;
  double last_t_s_ = 0.0;
  bool lossy_ = false;
};

}  // namespace cyclops::control
