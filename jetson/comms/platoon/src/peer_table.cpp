#include "cyclops/comms/platoon/peer_table.hpp"

#include <chrono>

#include "cyclops/common/clock.hpp"

namespace cyclops::comms::platoon {

bool PeerTable::Update(const WireState& state, std::int64_t source_ns, std::int64_t wall_now_ns,
                       TimePoint now) {
  auto [it, inserted] = peers_.try_emplace(state.truck_id);
  PeerRecord& r = it->second;
  if (!inserted && now - r.received > kRestartSilence) {
    ++r.restarts;
  } else if (!inserted) {
    // Modular distance, so that the comparison survives the counter's wrap.
    const std::uint32_t ahead = state.sequence_number - r.state.sequence_number;
    if (ahead == 0 || ahead > 0x8000'0000u) {
      ++r.out_of_order;
      return false;
    }
    r.missing += ahead - 1;
  }
  r.state = state;
  r.received = now;
  r.latency_ns = wall_now_ns - source_ns;
  ++r.samples;
  return true;
}

std::vector<PeerView> PeerTable::View(TimePoint now, Duration stale_after) const {
  std::vector<PeerView> out;
  out.reserve(peers_.size());
  for (const auto& [id, record] : peers_) {
    const Duration age = now - record.received;
    out.push_back({id, record, ToSeconds(age), age > stale_after});
  }
  return out;
}

const PeerRecord* PeerTable::Find(std::uint32_t truck_id) const {
  const auto it = peers_.find(truck_id);
  return it == peers_.end() ? nullptr : &it->second;
}

}  // namespace cyclops::comms::platoon
