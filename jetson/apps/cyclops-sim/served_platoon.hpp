#pragma once

// `cyclops-sim serve`: the world in real time, each truck's program a process of its own
// (cyclops-truck). Per truck, in one directory:
//   <name>.opencr  the virtual OpenCR: the world's firmware core for that truck on a pty, the
//                  link protocol through libserialport as on a truck;
//   <name>.lidar   an emulated RPLidar A3 on a pty, sweeping the world as it is when each beam
//                  fires;
//   <name>.camera  a Unix socket carrying the frames its simulated camera takes (`sim:PATH`).
// The scenario's centre publishes on the platoon network (Cyclone DDS) as cyclops-center does,
// and the trucks' own states, heard there, are what the report knows of their programs.

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cyclops/comms/platoon/credentials.hpp"
#include "cyclops/comms/platoon/dds_node.hpp"
#include "cyclops/sim/runner.hpp"
#include "cyclops/sim/scenario.hpp"
#include "emulated_rplidar.hpp"
#include "frame_server.hpp"
#include "pty_link.hpp"
#include "wall_pacer.hpp"
#include "world_scan_source.hpp"

namespace cyclops::apps {

struct ServeOptions {
  std::string dir;  // where the endpoints go
  comms::platoon::DdsOptions dds;
  std::string credentials;  // sign the centre's commands as "center" (empty: unsigned)
  double lidar_mounting_yaw_deg = 180.0;
};

// Bytes on their way to a pty that has not taken them yet. A truck process that does not read
// (not started, or gone) leaves them to pile up: beyond a bound the oldest go, counted.
class PtyQueue {
 public:
  void Push(std::span<const std::uint8_t> bytes);
  void Drain(drivers::rplidar::emulator::PtyLink& pty);
  std::uint64_t overflowed() const { return overflowed_; }

 private:
  static constexpr std::size_t kMaxBytes = 1 << 16;
  std::deque<std::uint8_t> bytes_;
  std::uint64_t overflowed_ = 0;
};

class ServedPlatoon final : public sim::TruckHost {
 public:
  static Result<std::unique_ptr<ServedPlatoon>> Create(const ServeOptions& options,
                                                       const sim::Scenario& scenario);

  // Blocks until every truck's program has written to its OpenCR (so the world's clock starts
  // with the platoon up, as the lock-step run's does), at most `timeout_s`. What they wrote
  // waits for the firmware.
  Status WaitForTrucks(double timeout_s);

  void Pace(double sim_s) override { pacer_.Pace(sim_s); }
  void Exchange(std::size_t truck, ByteStream& link) override;
  void OnFrame(std::size_t truck, const cv::Mat& frame, double sim_s) override;
  void OnWorld(const sim::World& world, const std::vector<bool>& lidar_out) override;
  void OnCenter(const CenterCommand& command) override;
  std::optional<PlatoonState> Reported(std::size_t truck) const override;

  // One line per truck: its endpoints, for the processes to be pointed at.
  std::vector<std::string> Endpoints() const;
  // One line per truck: what crossed each cable; then one for the platoon network: the
  // centre's commands that went out and those that did not, and the states refused.
  std::vector<std::string> Summary() const;

 private:
  struct Truck {
    std::string name;
    std::uint32_t id = 0;
    std::unique_ptr<drivers::rplidar::emulator::PtyLink> opencr;
    PtyQueue to_truck;
    std::vector<std::uint8_t> before_start;  // what the program wrote before the world started
    std::uint64_t link_bytes_in = 0;
    std::uint64_t link_bytes_out = 0;
    std::unique_ptr<WorldScanSource> view;
    std::unique_ptr<drivers::rplidar::emulator::EmulatedRplidar> lidar;
    std::unique_ptr<drivers::rplidar::emulator::PtyLink> lidar_pty;
    PtyQueue to_lidar_host;
    std::unique_ptr<FrameServer> camera;
    std::optional<PlatoonState> reported;
    std::uint64_t states_heard = 0;
  };

  ServedPlatoon() = default;
  // The lidars' requests and scans, and the cameras' readers; a truck with `lidar_out` set
  // (a lidar dropout fault) hears nothing from its lidar.
  void ServiceDevices(const std::vector<bool>& lidar_out);

  std::string dir_;
  std::vector<Truck> trucks_;
  std::unique_ptr<comms::platoon::PlatoonNode> node_;
  std::shared_ptr<const comms::platoon::PlatoonCredentials> credentials_;
  SteadyClock clock_;
  WallPacer pacer_;
  std::uint64_t steps_ = 0;
  std::uint64_t states_refused_ = 0;
  std::uint64_t commands_sent_ = 0;
  std::uint64_t commands_unsent_ = 0;
  std::string last_unsent_why_;
};

}  // namespace cyclops::apps
