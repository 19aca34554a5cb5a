// cyclops-opencr-host: the OpenCR firmware core as a Linux process (a "virtual OpenCR"). It
// serves the real link protocol on a pseudo-terminal and drives a bench plant (motor map with a
// lag, wheel encoder), so the Jetson side can be run and tested without a board.

#include <poll.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include "cyclops/build_info.hpp"
#include "cyclops/fw/firmware.hpp"
#include "cyclops/fw/params.hpp"
#include "file_param_store.hpp"
#include "host_clock.hpp"
#include "itimer_watchdog.hpp"
#include "plant.hpp"
#include "pty_channel.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;

void OnSignal(int) {
  g_stop = 1;
}

}  // namespace

namespace {

int Run(int argc, char** argv) {
  CLI::App app{"The OpenCR firmware core as a Linux process, serving the link on a pty.",
               "cyclops-opencr-host"};
  std::string link_path;
  unsigned truck_id = 0;
  int plant_truck = -1;
  double duration_s = 0.0;
  float plant_lag_s = 0.25f;
  std::string params_path;
  app.add_option("--link", link_path, "Symlink to create to the pty slave (e.g. /tmp/opencr0)");
  app.add_option("--truck-id", truck_id, "Truck id: selects the default motor map (0 LV, 1, 2)")
      ->check(CLI::Range(0u, 15u));
  app.add_option("--plant-truck", plant_truck,
                 "Whose Table II motor map the bench plant follows (default: --truck-id)")
      ->check(CLI::Range(0, 2));
  app.add_option("--plant-lag", plant_lag_s, "Plant speed lag while driven, s")
      ->check(CLI::Range(0.01f, 5.0f));
  app.add_option("--params", params_path,
                 "File standing in for the parameter flash sector (default: memory only)");
  app.add_option("--duration", duration_s, "Exit after this many seconds (0: run until killed)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  using namespace cyclops::fw;  // NOLINT(google-build-using-namespace): composition root
  try {
    host::PtyChannel channel = host::PtyChannel::Open(link_path);
    const Params params = Params::ForTruck(truck_id);
    const Params plant_map =
        Params::ForTruck(plant_truck < 0 ? truck_id : static_cast<unsigned>(plant_truck));
    sim::Plant::Config plant_config = sim::Plant::Defaults(
        plant_map.motor_a_mps_per_us2, plant_map.motor_b_mps_per_us, plant_map.motor_c_mps);
    plant_config.drive_lag_s = plant_lag_s;
    sim::Plant plant(plant_config);
    host::HostClock clock;
    host::ItimerWatchdog watchdog(500);
    host::FileParamStore store(params_path);
    const hal::Board board{
        clock, channel,  plant.esc(), plant.servo(),
        plant, watchdog, store,       cyclops_link_ResetCause_RESET_CAUSE_POWER_ON};
    Firmware firmware(board, params, cyclops::kBuildId);

    std::printf("cyclops-opencr-host: truck %u serving the link on %s%s%s\n", truck_id,
                channel.slave_path().c_str(), link_path.empty() ? "" : " as ", link_path.c_str());
    std::fflush(stdout);

    const auto end_us = static_cast<std::uint64_t>(duration_s * 1e6);
    while (g_stop == 0 && (end_us == 0 || clock.NowUs() < end_us)) {
      plant.Advance(clock.NowUs());
      firmware.Poll();
      channel.Flush();
      const std::uint64_t now = clock.NowUs();
      const std::uint64_t next = firmware.next_deadline_us();
      // Sleep until the next tick or the next byte, at most 1 ms so the plant stays fine-grained.
      const int wait_ms =
          next > now ? static_cast<int>(std::min<std::uint64_t>((next - now) / 1000, 1)) : 0;
      pollfd fd{channel.master_fd(), POLLIN, 0};
      poll(&fd, 1, wait_ms);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cyclops-opencr-host: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cyclops-opencr-host: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "cyclops-opencr-host: unexpected error\n");
  }
  return 1;
}
