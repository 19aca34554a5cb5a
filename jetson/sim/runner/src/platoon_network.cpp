#include "cyclops/sim/platoon_network.hpp"

namespace cyclops::sim {

PlatoonNetwork::PlatoonNetwork(NetworkSpec spec, std::size_t trucks, std::uint64_t seed)
    : spec_(spec),
      rng_(seed ^ 0x6E657477'6F726Bull),
      isolated_(trucks, false),
      extra_delay_s_(trucks, 0.0) {}

double PlatoonNetwork::Uniform() {
  // SplitMix64: the same stream on every platform, unlike the standard distributions.
  std::uint64_t z = (rng_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

void PlatoonNetwork::Send(std::size_t from, std::size_t to, const Message& message, double now_s) {
  ++counters_.sent;
  // Both draws happen for every message, so that one truck's fault does not shift the random
  // stream of everyone else's traffic.
  const double loss_draw = Uniform();
  const double jitter_draw = Uniform();
  if ((from != kCenter && isolated_[from]) || isolated_[to]) {
    ++counters_.cut;
    return;
  }
  if (loss_draw < spec_.loss) {
    ++counters_.lost;
    return;
  }
  double delay = spec_.delay_s + spec_.jitter_s * jitter_draw + extra_delay_s_[to];
  if (from != kCenter) {
    delay += extra_delay_s_[from];
  }
  queue_.push({now_s + delay, order_++, {to, message}});
}

void PlatoonNetwork::BroadcastState(std::size_t from, const PlatoonState& state, double now_s) {
  for (std::size_t to = 0; to < isolated_.size(); ++to) {
    if (to != from) {
      Send(from, to, state, now_s);
    }
  }
}

void PlatoonNetwork::SendCommand(const CenterCommand& command, double now_s) {
  Send(kCenter, 0, command, now_s);
}

std::vector<PlatoonNetwork::Delivery> PlatoonNetwork::TakeDue(double now_s) {
  std::vector<Delivery> due;
  while (!queue_.empty() && queue_.top().due_s <= now_s) {
    due.push_back(queue_.top().delivery);
    queue_.pop();
    ++counters_.delivered;
  }
  return due;
}

}  // namespace cyclops::sim
