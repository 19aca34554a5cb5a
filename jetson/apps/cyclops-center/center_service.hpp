#pragma once

// The control centre: it holds the platoon's targets and the e-stop, republishes them as a
// PlatoonCommand a few times a second (the leader treats silence as a lost centre), and keeps
// what it hears of every truck and every event for the dashboard and `status`. Thread-safe:
// the HTTP server's threads call it while the main loop ticks.

#include <cstdint>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "center_viewer.hpp"
#include "cyclops/comms/platoon/credentials.hpp"
#include "cyclops/comms/platoon/dds_node.hpp"
#include "cyclops/comms/platoon/peer_table.hpp"
#include "cyclops/interfaces/truck_geometry.hpp"

namespace cyclops::apps {

struct CenterConfig {
  std::string issuer = "cyclops-center";
  double rate_hz = 10.0;
  double speed_mps = 0.0;
  double gap_m = 1.2;
  // The highest target it sends: the platform's envelope (the trucks saturate at V_r^max).
  double max_speed_mps = PlatoonLimits{}.envelope_speed_mps;
  double min_gap_m = 0.2;
  double max_gap_m = 5.0;
  // A truck unheard for this long is shown stale.
  double stale_after_s = 0.5;
  // How long a clear is repeated, so that every truck hears it.
  double clear_for_s = 1.0;
};

class CenterService {
 public:
  // With `credentials`, commands are signed and only authentic truck states are shown.
  CenterService(const CenterConfig& config, comms::platoon::PlatoonNode& node,
                std::shared_ptr<const comms::platoon::PlatoonCredentials> credentials = nullptr);

  // Targets outside the limits are refused with the reason, and nothing changes.
  Status SetTargets(double speed_mps, double gap_m);
  void EmergencyStop();
  void Clear();

  // Publishes the command when due and takes what has arrived; returns the texts of the events
  // that came, for the console. `now`: the steady clock.
  std::vector<std::string> Tick(TimePoint now, std::int64_t wall_ns);

  struct Targets {
    double speed_mps;
    double gap_m;
  };
  Targets targets() const;

  // Targets, e-stop, trucks (with their age and whether stale) and the last events.
  nlohmann::json Snapshot(TimePoint now) const;

  // From now on, everything it hears and sends also goes to `viewer` (its live Foxglove
  // server), with its view of the platoon at status_hz.
  void ShowTo(CenterViewer* viewer, double status_hz = 5.0);

 private:
  static constexpr std::size_t kEventsKept = 100;

  CenterConfig config_;
  comms::platoon::PlatoonNode& node_;
  std::shared_ptr<const comms::platoon::PlatoonCredentials> credentials_;
  std::uint64_t unauthenticated_ = 0;
  mutable std::mutex mutex_;
  double speed_mps_;
  double gap_m_;
  bool estop_ = false;
  std::optional<TimePoint> clear_until_;
  bool clear_requested_ = false;
  std::uint32_t sequence_ = 0;
  std::optional<TimePoint> next_publish_;
  comms::platoon::PeerTable peers_;
  std::deque<nlohmann::json> events_;
  std::uint64_t events_total_ = 0;
  CenterViewer* viewer_ = nullptr;
  double status_hz_ = 5.0;
  std::optional<TimePoint> next_status_;

  void ShowViewerTopics(TimePoint now, std::int64_t wall_ns);
};

}  // namespace cyclops::apps
