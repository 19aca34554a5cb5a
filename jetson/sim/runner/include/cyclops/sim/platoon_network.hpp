#pragma once

// The platoon's wireless network inside the lock-step simulator: every truck's V2V state goes
// to every other truck, and the control centre's commands to the leader, each message after
// the configured delay plus uniform jitter, or lost with the configured probability. Faults
// cut one truck off or delay its traffic. Deterministic for a seed; messages due at the same
// time arrive in the order they were sent.

#include <cstdint>
#include <queue>
#include <variant>
#include <vector>

#include "cyclops/interfaces/messages.hpp"
#include "cyclops/sim/scenario.hpp"

namespace cyclops::sim {

class PlatoonNetwork {
 public:
  using Message = std::variant<PlatoonState, CenterCommand>;
  struct Delivery {
    std::size_t to = 0;  // truck index
    Message message;
  };
  struct Counters {
    std::uint64_t sent = 0;
    std::uint64_t lost = 0;  // to the network's loss
    std::uint64_t cut = 0;   // to an isolation fault
    std::uint64_t delivered = 0;
  };

  PlatoonNetwork(NetworkSpec spec, std::size_t trucks, std::uint64_t seed);

  // Truck `from`'s state, to every other truck.
  void BroadcastState(std::size_t from, const PlatoonState& state, double now_s);
  // The centre's command, to the leader (truck 0).
  void SendCommand(const CenterCommand& command, double now_s);
  // Messages due by now, in delivery order.
  std::vector<Delivery> TakeDue(double now_s);

  // Faults: every message to or from the truck is lost; or delayed by `extra_s` more.
  void SetIsolated(std::size_t truck, bool isolated) { isolated_[truck] = isolated; }
  void SetExtraDelay(std::size_t truck, double extra_s) { extra_delay_s_[truck] = extra_s; }

  const Counters& counters() const { return counters_; }

 private:
  struct InFlight {
    double due_s = 0.0;
    std::uint64_t order = 0;
    Delivery delivery;
    bool operator>(const InFlight& other) const {
      return due_s != other.due_s ? due_s > other.due_s : order > other.order;
    }
  };
  // Sends from a node (a truck index, or kCenter) to a truck.
  static constexpr std::size_t kCenter = static_cast<std::size_t>(-1);
  void Send(std::size_t from, std::size_t to, const Message& message, double now_s);
  double Uniform();  // [0, 1)

  NetworkSpec spec_;
  std::uint64_t rng_;
  std::uint64_t order_ = 0;
  std::vector<bool> isolated_;
  std::vector<double> extra_delay_s_;
  std::priority_queue<InFlight, std::vector<InFlight>, std::greater<>> queue_;
  Counters counters_;
};

}  // namespace cyclops::sim
