// cyclops-rplidar-emu: an emulated RPLidar A3 on a pseudo-terminal. It answers the driver's
// requests and streams scans of a CSV recording or a simple scene in real time, in the scan
// format requested, with faults injected on request, and can be unplugged and plugged back in
// (a fresh pty behind the same link, as a USB replug gives a new device).

#include <poll.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <csignal>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "box_scene.hpp"
#include "cyclops/common/clock.hpp"
#include "emulated_rplidar.hpp"
#include "pty_link.hpp"
#include "scan_source.hpp"

namespace {

namespace emu = cyclops::drivers::rplidar::emulator;

volatile std::sig_atomic_t g_stop = 0;

// What the pty does not take at once waits here, up to a limit, so that a host descheduled for
// a moment (a loaded test machine) loses nothing; beyond it bytes are lost, as a UART without
// flow control loses them. 64 KB is 1.5 s of legacy capsules, 0.8 s of standard nodes.
constexpr std::size_t kMaxBacklog = std::size_t{64} * 1024;

void OnSignal(int /*signal*/) {
  g_stop = 1;
}

struct Options {
  std::string link;
  std::string csv;
  std::string scene;
  emu::BoxSceneConfig box;
  emu::EmulatorConfig device;
  std::string health = "good";
  unsigned health_error_code = 1;
  double spinup_ms = 200.0;
  double unplug_at_s = -1.0;
  double replug_after_s = 1.0;
  double duration_s = 0.0;
};

double SinceS(cyclops::TimePoint from, cyclops::TimePoint to) {
  return cyclops::ToSeconds(to - from);
}

void PrintCounters(const emu::EmulatorCounters& c, std::uint64_t bytes_lost) {
  std::printf(
      "cyclops-rplidar-emu: requests=%llu request_checksum_errors=%llu scans=%llu resets=%llu "
      "packets=%llu corrupted=%llu truncated=%llu reordered=%llu garbage_bursts=%llu "
      "samples_skipped=%llu bytes_lost=%llu\n",
      static_cast<unsigned long long>(c.requests),
      static_cast<unsigned long long>(c.request_checksum_errors),
      static_cast<unsigned long long>(c.scans_started), static_cast<unsigned long long>(c.resets),
      static_cast<unsigned long long>(c.packets), static_cast<unsigned long long>(c.corrupted),
      static_cast<unsigned long long>(c.truncated), static_cast<unsigned long long>(c.reordered),
      static_cast<unsigned long long>(c.garbage_bursts),
      static_cast<unsigned long long>(c.samples_skipped),
      static_cast<unsigned long long>(bytes_lost));
}

int Serve(const Options& o, const emu::ScanSource& source) {
  emu::EmulatorConfig config = o.device;
  config.spinup = std::chrono::duration_cast<cyclops::Duration>(
      std::chrono::duration<double, std::milli>(o.spinup_ms));
  config.health = o.health == "error"     ? cyclops::drivers::rplidar::HealthStatus::kError
                  : o.health == "warning" ? cyclops::drivers::rplidar::HealthStatus::kWarning
                                          : cyclops::drivers::rplidar::HealthStatus::kGood;
  config.health_error_code = static_cast<std::uint16_t>(o.health_error_code);
  emu::EmulatedRplidar device(config, source);

  auto opened = emu::PtyLink::Open(o.link);
  if (!opened.ok()) {
    std::fprintf(stderr, "cyclops-rplidar-emu: %s\n", opened.status().message().c_str());
    return 1;
  }
  std::unique_ptr<emu::PtyLink> pty = std::move(opened).value();
  std::printf("cyclops-rplidar-emu: RPLidar A3 on %s as %s\n", pty->slave_path().c_str(),
              o.link.c_str());
  std::fflush(stdout);

  const cyclops::SteadyClock clock;
  const cyclops::TimePoint start = clock.Now();
  bool unplugged = false;
  // Never, until an unplug sets it (a plain time: gcc's -O2 misreads an optional here).
  cyclops::TimePoint replug_at = cyclops::TimePoint::max();
  std::uint64_t bytes_lost = 0;
  std::vector<std::uint8_t> backlog;
  std::array<std::uint8_t, 512> buffer{};
  while (g_stop == 0) {
    const cyclops::TimePoint now = clock.Now();
    if (o.duration_s > 0.0 && SinceS(start, now) >= o.duration_s) {
      break;
    }
    if (o.unplug_at_s >= 0.0 && !unplugged && SinceS(start, now) >= o.unplug_at_s) {
      pty.reset();
      device.PowerCycle();
      backlog.clear();
      unplugged = true;
      replug_at = now + std::chrono::duration_cast<cyclops::Duration>(
                            std::chrono::duration<double>(o.replug_after_s));
      std::printf("cyclops-rplidar-emu: unplugged\n");
      std::fflush(stdout);
    }
    if (now >= replug_at) {
      replug_at = cyclops::TimePoint::max();
      auto again = emu::PtyLink::Open(o.link);
      if (!again.ok()) {
        std::fprintf(stderr, "cyclops-rplidar-emu: %s\n", again.status().message().c_str());
        return 1;
      }
      pty = std::move(again).value();
      std::printf("cyclops-rplidar-emu: plugged back in on %s\n", pty->slave_path().c_str());
      std::fflush(stdout);
    }
    if (pty) {
      for (std::size_t n = pty->Read(buffer); n > 0; n = pty->Read(buffer)) {
        device.Receive(std::span<const std::uint8_t>(buffer).first(n), now);
      }
    }
    device.Advance(now);
    const std::vector<std::uint8_t> out = device.TakeOutput();
    const std::size_t room = kMaxBacklog - std::min(kMaxBacklog, backlog.size());
    const std::size_t kept = std::min(room, out.size());
    backlog.insert(backlog.end(), out.begin(), out.begin() + static_cast<std::ptrdiff_t>(kept));
    bytes_lost += out.size() - kept;
    if (pty) {
      const std::size_t written = pty->Write(backlog);
      backlog.erase(backlog.begin(), backlog.begin() + static_cast<std::ptrdiff_t>(written));
      pollfd fd{pty->master_fd(), POLLIN, 0};
      poll(&fd, 1, 1);
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  PrintCounters(device.counters(), bytes_lost);
  return 0;
}

int Run(int argc, char** argv) {
  CLI::App app{
      "An emulated Slamtec RPLidar A3 on a pty: answers the protocol's requests and streams "
      "scans (standard, legacy or dense express) of a CSV recording or a box scene in real "
      "time, with optional faults. CSV: one sample a line, revolution,angle_deg,range_m,quality "
      "(device frame: clockwise degrees from the lidar's 0; quality 0-63, 0 = no return); the "
      "revolutions repeat cyclically. See docs/rplidar.md.",
      "cyclops-rplidar-emu"};
  Options o;
  app.add_option("--link", o.link, "Symlink to create to the pty slave (e.g. /tmp/rplidar0)")
      ->required();
  auto* csv = app.add_option("--csv", o.csv, "Scan source: a CSV file (format above)")
                  ->check(CLI::ExistingFile);
  auto* scene = app.add_option("--scene", o.scene, "Scan source: a scene; 'box'")
                    ->check(CLI::IsMember({"box"}));
  csv->excludes(scene);
  app.add_option("--box-distance-m", o.box.distance_m,
                 "Box: distance from the lidar to its near face, straight ahead")
      ->check(CLI::Range(0.05, 30.0))
      ->capture_default_str();
  app.add_option("--box-lateral-m", o.box.lateral_m, "Box: its centre's offset, left positive")
      ->check(CLI::Range(-10.0, 10.0))
      ->capture_default_str();
  app.add_option("--box-width-m", o.box.width_m, "Box: its width")
      ->check(CLI::Range(0.01, 10.0))
      ->capture_default_str();
  app.add_option("--box-depth-m", o.box.depth_m, "Box: its depth")
      ->check(CLI::Range(0.01, 20.0))
      ->capture_default_str();
  app.add_option("--wall-radius-m", o.box.wall_radius_m,
                 "A round wall around everything at this radius (0: none)")
      ->check(CLI::Range(0.0, 30.0))
      ->capture_default_str();
  app.add_option("--mount-yaw-deg", o.box.mounting_yaw_deg,
                 "Where the lidar's 0 direction points, counter-clockwise from forward")
      ->check(CLI::Range(-360.0, 360.0))
      ->capture_default_str();
  app.add_option("--rate-hz", o.device.rotation_hz, "Revolutions per second")
      ->check(CLI::Range(1.0, 20.0))
      ->capture_default_str();
  app.add_option("--sample-rate-hz", o.device.sample_rate_hz, "Measurements per second")
      ->check(CLI::Range(500.0, 32000.0))
      ->capture_default_str();
  app.add_option("--spinup-ms", o.spinup_ms, "Motor spin-up before the first data")
      ->check(CLI::Range(0.0, 10000.0))
      ->capture_default_str();
  app.add_option("--range-noise-m", o.device.range_noise_m, "Range noise, one sigma")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--corrupt-every", o.device.faults.corrupt_every,
                 "Every N-th data packet with a bad checksum or check bit (0: never)");
  app.add_option("--truncate-every", o.device.faults.truncate_every,
                 "Every N-th data packet cut short (0: never)");
  app.add_option("--reorder-every", o.device.faults.reorder_every,
                 "Every N-th data packet sent after the next one (0: never)");
  app.add_option("--garbage-every", o.device.faults.garbage_every,
                 "Every N-th data packet followed by 1-16 random bytes (0: never)");
  app.add_option("--health", o.health,
                 "Health reported: good, warning, or error (a protection stop: scans are refused "
                 "until a RESET)")
      ->check(CLI::IsMember({"good", "warning", "error"}))
      ->capture_default_str();
  app.add_option("--health-error-code", o.health_error_code,
                 "Error code reported with a warning or an error")
      ->check(CLI::Range(0u, 65535u))
      ->capture_default_str();
  app.add_option("--unplug-at", o.unplug_at_s,
                 "Seconds after start to unplug: close the pty and remove the link")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--replug-after", o.replug_after_s,
                 "Seconds after the unplug to plug back in on a fresh pty behind the same link")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--seed", o.device.seed, "Seed of the noise and the faults")
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "Exit after this many seconds (0: run until killed)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  if (o.csv.empty() && o.scene.empty()) {
    std::fprintf(stderr,
                 "cyclops-rplidar-emu: a scan source is required: --csv FILE or --scene box\n");
    return 2;
  }

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  if (!o.csv.empty()) {
    auto loaded = emu::CsvScan::Load(o.csv);
    if (!loaded.ok()) {
      std::fprintf(stderr, "cyclops-rplidar-emu: %s\n", loaded.status().message().c_str());
      return 2;
    }
    return Serve(o, *loaded);
  }
  const emu::BoxScene box(o.box);
  return Serve(o, box);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cyclops-rplidar-emu: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "cyclops-rplidar-emu: unexpected error\n");
  }
  return 1;
}
