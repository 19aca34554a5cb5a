#include "served_platoon.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <thread>

#include "cyclops/comms/platoon/wire.hpp"
#include "cyclops/sim/world.hpp"

namespace cyclops::apps {
namespace {

using drivers::rplidar::emulator::EmulatedRplidar;
using drivers::rplidar::emulator::EmulatorConfig;
using drivers::rplidar::emulator::PtyLink;

constexpr std::string_view kIssuer = "cyclops-sim";
// States are taken from the network every this many steps (milliseconds): the report samples
// at 100 Hz at most.
constexpr std::uint64_t kStatePollSteps = 5;

std::int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string PathIn(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

}  // namespace

void PtyQueue::Push(std::span<const std::uint8_t> bytes) {
  bytes_.insert(bytes_.end(), bytes.begin(), bytes.end());
  if (bytes_.size() > kMaxBytes) {
    const std::size_t excess = bytes_.size() - kMaxBytes;
    bytes_.erase(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(excess));
    overflowed_ += excess;
  }
}

void PtyQueue::Drain(PtyLink& pty) {
  std::array<std::uint8_t, 4096> chunk{};
  while (!bytes_.empty()) {
    const std::size_t n = std::min(chunk.size(), bytes_.size());
    std::copy_n(bytes_.begin(), n, chunk.begin());
    const std::size_t written = pty.Write(std::span(chunk.data(), n));
    bytes_.erase(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(written));
    if (written < n) {
      return;  // the pty is full: the rest at the next step
    }
  }
}

Result<std::unique_ptr<ServedPlatoon>> ServedPlatoon::Create(const ServeOptions& options,
                                                             const sim::Scenario& scenario) {
  std::error_code ec;
  std::filesystem::create_directories(options.dir, ec);
  if (ec) {
    return Status(StatusCode::kUnavailable, options.dir + ": " + ec.message());
  }
  std::unique_ptr<ServedPlatoon> served(new ServedPlatoon());
  served->dir_ = options.dir;
  if (!options.credentials.empty()) {
    auto loaded = comms::platoon::PlatoonCredentials::Load(options.credentials, "center");
    if (!loaded.ok()) {
      return loaded.status();
    }
    served->credentials_ = std::move(loaded).value();
  }
  // The world speaks for the centre: with credentials, as the centre's member.
  auto node = comms::platoon::PlatoonNode::Create(
      served->credentials_ ? comms::platoon::Secured(options.dds, *served->credentials_)
                           : options.dds);
  if (!node.ok()) {
    return node.status();
  }
  served->node_ = std::move(node).value();
  served->trucks_.resize(scenario.trucks.size());
  for (std::size_t i = 0; i < scenario.trucks.size(); ++i) {
    Truck& t = served->trucks_[i];
    t.name = scenario.trucks[i].name;
    t.id = scenario.trucks[i].id;
    auto opencr = PtyLink::Open(PathIn(options.dir, t.name + ".opencr"));
    if (!opencr.ok()) {
      return opencr.status();
    }
    t.opencr = std::move(opencr).value();
    auto lidar_pty = PtyLink::Open(PathIn(options.dir, t.name + ".lidar"));
    if (!lidar_pty.ok()) {
      return lidar_pty.status();
    }
    t.lidar_pty = std::move(lidar_pty).value();
    auto camera = FrameServer::Listen(PathIn(options.dir, t.name + ".camera"));
    if (!camera.ok()) {
      return camera.status();
    }
    t.camera = std::move(camera).value();
    const std::uint64_t seed = scenario.seed * 1'000'003u + i;
    t.view = std::make_unique<WorldScanSource>(i, options.lidar_mounting_yaw_deg, seed);
    EmulatorConfig lidar;
    const sim::TruckSpec spec = sim::TruckSpec::ForTruck(t.id, t.name);
    lidar.rotation_hz = spec.lidar.rate_hz;
    lidar.range_noise_m = spec.lidar.range_noise_m;
    lidar.seed = seed;
    t.lidar = std::make_unique<EmulatedRplidar>(lidar, *t.view);
  }
  return served;
}

Status ServedPlatoon::WaitForTrucks(double timeout_s) {
  const TimePoint until =
      clock_.Now() + std::chrono::duration_cast<Duration>(std::chrono::duration<double>(timeout_s));
  std::array<std::uint8_t, 4096> buffer{};
  while (true) {
    bool all = true;
    for (Truck& t : trucks_) {
      const std::size_t n = t.opencr->Read(buffer);
      t.before_start.insert(t.before_start.end(), buffer.begin(),
                            buffer.begin() + static_cast<std::ptrdiff_t>(n));
      all = all && !t.before_start.empty();
    }
    // The lidars and cameras answer already: a driver starting up does not wait.
    ServiceDevices({});
    if (all) {
      return Status::Ok();
    }
    if (clock_.Now() >= until) {
      std::string missing;
      for (const Truck& t : trucks_) {
        if (t.before_start.empty()) {
          missing += (missing.empty() ? "" : ", ") + t.name;
        }
      }
      return Status(StatusCode::kDeadlineExceeded,
                    "no truck program came up on the OpenCR link of " + missing);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void ServedPlatoon::ServiceDevices(const std::vector<bool>& lidar_out) {
  const TimePoint now = clock_.Now();
  std::array<std::uint8_t, 1024> buffer{};
  for (std::size_t i = 0; i < trucks_.size(); ++i) {
    Truck& t = trucks_[i];
    for (std::size_t n = t.lidar_pty->Read(buffer); n > 0; n = t.lidar_pty->Read(buffer)) {
      t.lidar->Receive(std::span(buffer.data(), n), now);
    }
    t.lidar->Advance(now);
    const std::vector<std::uint8_t> out = t.lidar->TakeOutput();
    // A dropout: the device goes silent, as a lidar whose USB link fails does.
    if (i >= lidar_out.size() || !lidar_out[i]) {
      t.to_lidar_host.Push(out);
    }
    t.to_lidar_host.Drain(*t.lidar_pty);
    t.camera->Flush();
  }
}

void ServedPlatoon::Exchange(std::size_t truck, ByteStream& link) {
  Truck& t = trucks_[truck];
  std::array<std::uint8_t, 4096> buffer{};
  // The cable may be cut (a link-loss fault): the world's end drops what it is given then.
  if (!t.before_start.empty()) {
    (void)link.Write(t.before_start);
    t.link_bytes_in += t.before_start.size();
    t.before_start.clear();
  }
  for (std::size_t n = t.opencr->Read(buffer); n > 0; n = t.opencr->Read(buffer)) {
    (void)link.Write(std::span(buffer.data(), n));
    t.link_bytes_in += n;
  }
  for (;;) {
    const Result<std::size_t> n = link.Read(buffer, std::chrono::milliseconds(0));
    if (!n.ok() || *n == 0) {
      break;
    }
    t.to_truck.Push(std::span(buffer.data(), *n));
    t.link_bytes_out += *n;
  }
  t.to_truck.Drain(*t.opencr);
}

void ServedPlatoon::OnFrame(std::size_t truck, const cv::Mat& frame, double sim_s) {
  trucks_[truck].camera->Offer(frame, static_cast<std::uint64_t>(std::llround(sim_s * 1e9)));
}

void ServedPlatoon::OnWorld(const sim::World& world, const std::vector<bool>& lidar_out) {
  for (Truck& t : trucks_) {
    t.view->Update(world);
  }
  ServiceDevices(lidar_out);
  const TimePoint now = clock_.Now();
  if (++steps_ % kStatePollSteps != 0) {
    return;
  }
  for (const auto& r : node_->TakeStates()) {
    const auto truck = std::find_if(trucks_.begin(), trucks_.end(),
                                    [&](const Truck& t) { return t.id == r.data.truck_id; });
    if (truck == trucks_.end()) {
      continue;  // not a truck of this scenario
    }
    Result<PlatoonState> state = comms::platoon::FromWire(r.data, now);
    if (!state.ok()) {
      ++states_refused_;
      continue;
    }
    truck->reported = *state;
    ++truck->states_heard;
  }
  (void)node_->TakeCommands();
  (void)node_->TakeEvents();
}

void ServedPlatoon::OnCenter(const CenterCommand& command) {
  const comms::platoon::WireCommand wire = comms::platoon::ToWire(command, kIssuer, WallNs());
  // A command that could not go out is the trucks' to notice (the leader's centre timeout),
  // and the run's summary counts it.
  if (const Status s = node_->Write(wire); s.ok()) {
    ++commands_sent_;
  } else {
    ++commands_unsent_;
    last_unsent_why_ = s.message();
  }
}

std::optional<PlatoonState> ServedPlatoon::Reported(std::size_t truck) const {
  return trucks_[truck].reported;
}

std::vector<std::string> ServedPlatoon::Endpoints() const {
  std::vector<std::string> lines;
  for (const Truck& t : trucks_) {
    lines.push_back(t.name + ": --port " + PathIn(dir_, t.name + ".opencr") + " --lidar " +
                    PathIn(dir_, t.name + ".lidar") + " --camera sim:" + t.camera->path());
  }
  return lines;
}

std::vector<std::string> ServedPlatoon::Summary() const {
  std::vector<std::string> lines;
  for (const Truck& t : trucks_) {
    const FrameServerCounters c = t.camera->counters();
    const auto lidar = t.lidar->counters();
    lines.push_back(
        t.name + ": link " + std::to_string(t.link_bytes_in) + " B in, " +
        std::to_string(t.link_bytes_out) + " B out (" + std::to_string(t.to_truck.overflowed()) +
        " B overflowed); lidar " + std::to_string(lidar.packets) + " packets, " +
        std::to_string(lidar.scans_started) + " scans started; camera " + std::to_string(c.sent) +
        " of " + std::to_string(c.offered) + " frames sent, " + std::to_string(c.dropped) +
        " dropped; " + std::to_string(t.states_heard) + " states heard");
  }
  lines.push_back("platoon network: " + std::to_string(commands_sent_) + " centre commands sent, " +
                  std::to_string(commands_unsent_) + " not sent" +
                  (last_unsent_why_.empty() ? "" : " (last: " + last_unsent_why_ + ")") + "; " +
                  std::to_string(states_refused_) + " truck states refused");
  return lines;
}

}  // namespace cyclops::apps
