#pragma once

// cyclops-truck's platoon network on DDS: its state out at every control cycle (and an event
// at every mode change), the other trucks' states and the centre's commands in.
//
// The stack orders what it hears by sequence number, so the transport renumbers on arrival:
// per truck, +1 for every state newer than the last (PeerTable) plus the numbers it skipped
// (lost on the way: the stack's loss monitor counts them), and +1 for every command
// newer, by the issuer's stamp, than the last taken. A restarted truck or centre, or a second
// issuer, is then ordered by what it sends, not by where its counter starts. Stamps handed to
// the stack are the sending instant on this truck's own clock (its arrival less the latency
// the two wall clocks show; clocks on a WiFi platoon want chrony).

#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "cyclops/comms/platoon/credentials.hpp"
#include "cyclops/comms/platoon/dds_node.hpp"
#include "cyclops/comms/platoon/peer_table.hpp"
#include "cyclops/interfaces/sources.hpp"

namespace cyclops::comms::platoon {

// Nanoseconds of CLOCK_REALTIME.
std::int64_t WallClockNs();

struct TransportCounters {
  std::uint64_t states_published = 0;
  std::uint64_t events_published = 0;
  std::uint64_t publish_errors = 0;
  std::uint64_t states_accepted = 0;
  std::uint64_t commands_accepted = 0;
  std::uint64_t rejected = 0;        // refused by FromWire: a broken or foreign sender
  std::uint64_t stale_commands = 0;  // not newer than the last command taken
  std::uint64_t stale_states = 0;    // out of order or repeated
  // With credentials: states not signed by the truck they name (a genuine truck posing as
  // another; strangers DDS Security keeps out before this).
  std::uint64_t unauthenticated = 0;
};

class DdsPlatoonTransport final : public PlatoonTransport {
 public:
  using WallClock = std::function<std::int64_t()>;
  // With `credentials` (the node secured by them), states and events published are signed and
  // states received must be their truck's; without, nothing is signed or checked (a platoon on
  // one machine).
  DdsPlatoonTransport(PlatoonNode& node, const Clock& clock, std::uint32_t truck_id,
                      std::shared_ptr<const PlatoonCredentials> credentials = nullptr,
                      WallClock wall = WallClockNs);

  void Publish(const PlatoonState& state) override;
  std::vector<PlatoonMessage> Receive() override;
  // The lane detector's picture for the control centre (JPEG, rt/cyclops/camera_preview).
  Status PublishPreview(std::span<const std::uint8_t> jpeg);

  const TransportCounters& counters() const { return counters_; }
  const PeerTable& peers() const { return peers_; }
  // The last refusal's reason, for the log.
  const std::string& last_rejection() const { return last_rejection_; }

 private:
  TimePoint SentAt(std::int64_t source_ns, std::int64_t wall_now_ns, TimePoint now) const;

  PlatoonNode& node_;
  const Clock& clock_;
  std::uint32_t truck_id_;
  std::shared_ptr<const PlatoonCredentials> credentials_;
  WallClock wall_;
  PeerTable peers_;
  std::map<std::uint32_t, std::uint32_t> local_state_sequence_;
  std::uint32_t local_command_sequence_ = 0;
  std::int64_t newest_command_ns_ = 0;
  bool published_ = false;
  Mode last_mode_ = Mode::kNormal;
  std::uint32_t event_sequence_ = 0;
  TransportCounters counters_;
  std::string last_rejection_;
};

}  // namespace cyclops::comms::platoon
