#pragma once

// What one node knows of every truck it hears: the newest state, when it came, how old it was
// on arrival, and the samples lost or out of order on the way (from the trucks' sequence
// numbers). The centre's status and dashboard read it; a truck's transport keeps one too.

#include <cstdint>
#include <map>
#include <vector>

#include "cyclops/comms/platoon/wire.hpp"

namespace cyclops::comms::platoon {

struct PeerRecord {
  WireState state{};
  TimePoint received{};            // on this node's clock
  std::int64_t latency_ns = 0;     // wall clock at arrival minus the sender's stamp
  std::uint64_t samples = 0;       // accepted
  std::uint64_t missing = 0;       // sequence numbers skipped: lost on the way
  std::uint64_t out_of_order = 0;  // older than, or the same as, the newest: dropped
  std::uint64_t restarts = 0;      // states taken after a silence, whatever their number
};

struct PeerView {
  std::uint32_t truck_id = 0;
  PeerRecord record;
  double age_s = 0.0;  // since it arrived
  bool stale = false;  // older than the limit given
};

class PeerTable {
 public:
  static constexpr Duration kRestartSilence = std::chrono::seconds(1);

  // True if the state is newer than the one held, which it then replaces. Newer: a sequence
  // number ahead (modulo the counter's wrap), or any state from a truck silent for longer
  // than `kRestartSilence` (a restarted truck numbers from 1 again).
  bool Update(const WireState& state, std::int64_t source_ns, std::int64_t wall_now_ns,
              TimePoint now);
  std::vector<PeerView> View(TimePoint now, Duration stale_after) const;
  const PeerRecord* Find(std::uint32_t truck_id) const;

 private:
  std::map<std::uint32_t, PeerRecord> peers_;
};

}  // namespace cyclops::comms::platoon
