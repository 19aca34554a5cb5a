#include "cyclops/comms/platoon/dds_transport.hpp"

#include <algorithm>
#include <chrono>

namespace cyclops::comms::platoon {

std::int64_t WallClockNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

DdsPlatoonTransport::DdsPlatoonTransport(PlatoonNode& node, const Clock& clock,
                                         std::uint32_t truck_id,
                                         std::shared_ptr<const PlatoonCredentials> credentials,
                                         WallClock wall)
    : node_(node),
      clock_(clock),
      truck_id_(truck_id),
      credentials_(std::move(credentials)),
      wall_(std::move(wall)) {}

TimePoint DdsPlatoonTransport::SentAt(std::int64_t source_ns, std::int64_t wall_now_ns,
                                      TimePoint now) const {
  // A sender whose clock runs ahead would seem to send from the future: never after now.
  return now - Duration(std::max<std::int64_t>(0, wall_now_ns - source_ns));
}

void DdsPlatoonTransport::Publish(const PlatoonState& state) {
  const std::int64_t now_ns = wall_();
  WireState wire = ToWire(state, now_ns);
  wire.truck_id = truck_id_;
  if (credentials_) {
    SignInPlace(*credentials_, wire);
  }
  if (node_.Write(wire).ok()) {
    ++counters_.states_published;
  } else {
    ++counters_.publish_errors;
  }
  if (!published_ || state.mode != last_mode_) {
    // The first state is an event too: a centre started late learns every truck's mode.
    const Mode from = published_ ? last_mode_ : state.mode;
    WireEvent event = ModeChangeEvent(truck_id_, ++event_sequence_, now_ns, from, state);
    if (credentials_) {
      SignInPlace(*credentials_, event);
    }
    if (node_.Write(event).ok()) {
      ++counters_.events_published;
    } else {
      ++counters_.publish_errors;
    }
    published_ = true;
    last_mode_ = state.mode;
  }
}

Status DdsPlatoonTransport::PublishPreview(std::span<const std::uint8_t> jpeg) {
  return node_.WritePreview(truck_id_, wall_(), jpeg);
}

std::vector<PlatoonMessage> DdsPlatoonTransport::Receive() {
  std::vector<PlatoonMessage> out;
  const TimePoint now = clock_.Now();
  const std::int64_t wall_now = wall_();
  for (const Received<WireState>& r : node_.TakeStates()) {
    if (r.data.truck_id == truck_id_) {
      continue;  // another node claiming this truck's id
    }
    if (credentials_ && !Authentic(*credentials_, r.data)) {
      ++counters_.unauthenticated;
      last_rejection_ = TruckName(r.data.truck_id) + "'s state: not signed by its certificate";
      continue;
    }
    auto state = FromWire(r.data, SentAt(r.source_ns, wall_now, now));
    if (!state.ok()) {
      ++counters_.rejected;
      last_rejection_ = state.status().message();
      continue;
    }
    const PeerRecord* peer = peers_.Find(r.data.truck_id);
    const std::uint64_t missing_before = peer != nullptr ? peer->missing : 0;
    if (!peers_.Update(r.data, r.source_ns, wall_now, now)) {
      ++counters_.stale_states;
      continue;
    }
    // The numbers lost on the way are skipped here too: the stack measures the link's loss
    // from the gaps (control::LinkQuality). Capped, since a jump beyond any loss window says
    // nothing more and must not run the counter towards its wrap.
    const std::uint64_t skipped =
        std::min<std::uint64_t>(peers_.Find(r.data.truck_id)->missing - missing_before, 255);
    std::uint32_t& local = local_state_sequence_[r.data.truck_id];
    local += 1 + static_cast<std::uint32_t>(skipped);
    state->sequence = local;
    ++counters_.states_accepted;
    out.emplace_back(*state);
  }
  // With credentials only the centre may write commands (DDS Security's access control);
  // without, anyone on the domain may.
  for (const Received<WireCommand>& r : node_.TakeCommands()) {
    // Ordered by the command's own stamp (the issuer's clock, as its source timestamp is).
    if (r.data.stamp_ns <= newest_command_ns_) {
      ++counters_.stale_commands;
      continue;
    }
    auto command =
        FromWire(r.data, local_command_sequence_ + 1, SentAt(r.source_ns, wall_now, now));
    if (!command.ok()) {
      ++counters_.rejected;
      last_rejection_ = command.status().message();
      continue;
    }
    newest_command_ns_ = r.data.stamp_ns;
    ++local_command_sequence_;
    ++counters_.commands_accepted;
    out.emplace_back(*command);
  }
  return out;
}

}  // namespace cyclops::comms::platoon
