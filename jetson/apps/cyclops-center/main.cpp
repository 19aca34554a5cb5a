// cyclops-center: the platoon's control centre. `serve` joins the platoon network, republishes
// the targets and the e-stop, serves the dashboard and its JSON API on localhost, and serves
// what it hears to Foxglove (foxglove.websocket.v1, docs/viewers.md); `set`, `estop`, `clear`
// and `status` talk to a running centre over the JSON API.
#include <httplib.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>

#include "center_service.hpp"
#include "center_viewer.hpp"
#include "cyclops/comms/platoon/dds_transport.hpp"
#include "cyclops/comms/viewer/foxglove_server.hpp"
#include "cyclops/sim/track_scene.hpp"
#include "foxglove_services.hpp"
#include "http_api.hpp"

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int /*signal*/) {
  g_stop = true;
}

struct ServeOptions {
  std::string listen = "127.0.0.1:8470";
  std::uint32_t domain_id = 0;
  std::string dds_config;
  std::string credentials;
  double duration_s = 0.0;
  cyclops::apps::CenterConfig center;
  // The live Foxglove server: HOST:PORT, or "off".
  std::string foxglove = "127.0.0.1:8765";
  bool foxglove_commands = false;
  std::string track;
};

bool Loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

bool SplitHostPort(const std::string& address, std::string& host, int& port) {
  const auto colon = address.rfind(':');
  if (colon == std::string::npos) {
    return false;
  }
  host = address.substr(0, colon);
  try {
    port = std::stoi(address.substr(colon + 1));
  } catch (const std::exception&) {
    return false;
  }
  return port > 0 && port < 65536;
}

int Serve(const ServeOptions& o) {
  cyclops::comms::platoon::DdsOptions dds;
  dds.domain_id = o.domain_id;
  dds.config = o.dds_config;
  dds.read_viewer_topics = true;  // the trucks' poses and camera previews, for its viewers
  std::shared_ptr<const cyclops::comms::platoon::PlatoonCredentials> credentials;
  if (!o.credentials.empty()) {
    auto loaded = cyclops::comms::platoon::PlatoonCredentials::Load(o.credentials, "center");
    if (!loaded.ok()) {
      std::fprintf(stderr, "cyclops-center: %s\n", loaded.status().message().c_str());
      return 2;
    }
    credentials = *loaded;
    dds = cyclops::comms::platoon::Secured(dds, *credentials);
  }
  auto node = cyclops::comms::platoon::PlatoonNode::Create(dds);
  if (!node.ok()) {
    std::fprintf(stderr, "cyclops-center: platoon: %s\n", node.status().message().c_str());
    return 3;
  }
  cyclops::apps::CenterService center(o.center, **node, credentials);
  if (const cyclops::Status s = center.SetTargets(o.center.speed_mps, o.center.gap_m); !s.ok()) {
    std::fprintf(stderr, "cyclops-center: %s\n", s.message().c_str());
    return 2;
  }
  std::string host;
  int port = 0;
  if (!SplitHostPort(o.listen, host, port)) {
    std::fprintf(stderr, "cyclops-center: --listen %s: HOST:PORT\n", o.listen.c_str());
    return 2;
  }
  std::optional<cyclops::comms::viewer::SceneEntity> track;
  if (!o.track.empty()) {
    auto loaded = cyclops::sim::Track::Load(o.track);
    if (!loaded.ok()) {
      std::fprintf(stderr, "cyclops-center: --track: %s\n", loaded.status().message().c_str());
      return 2;
    }
    track = cyclops::sim::TrackScene(*loaded);
  }
  std::unique_ptr<cyclops::comms::viewer::FoxgloveServer> foxglove;
  std::unique_ptr<cyclops::apps::CenterViewer> viewer;
  std::string foxglove_url;
  if (o.foxglove != "off") {
    cyclops::comms::viewer::FoxgloveServerOptions fo;
    int fport = 0;
    if (!SplitHostPort(o.foxglove, fo.host, fport)) {
      std::fprintf(stderr, "cyclops-center: --foxglove %s: HOST:PORT or off\n", o.foxglove.c_str());
      return 2;
    }
    fo.port = static_cast<std::uint16_t>(fport);
    fo.name = "cyclops-center";
    auto started = cyclops::comms::viewer::FoxgloveServer::Start(fo);
    if (!started.ok()) {
      std::fprintf(stderr, "cyclops-center: foxglove: %s\n", started.status().message().c_str());
      return 3;
    }
    foxglove = std::move(started).value();
    viewer = std::make_unique<cyclops::apps::CenterViewer>(*foxglove, track);
    center.ShowTo(viewer.get());
    foxglove_url = "ws://" + fo.host + ":" + std::to_string(foxglove->port());
    // The platoon's commands from a viewer only where whoever reaches the server may command
    // the platoon anyway: on this machine, as the HTTP API (or when the operator says so).
    if (Loopback(fo.host) || o.foxglove_commands) {
      cyclops::apps::AddCenterServices(*foxglove, center);
    }
    std::printf("cyclops-center: Foxglove on %s%s\n", foxglove_url.c_str(),
                Loopback(fo.host) || o.foxglove_commands
                    ? " (targets and e-stop as services)"
                    : " (view only: --foxglove-commands offers the targets and e-stop)");
  }
  const cyclops::SteadyClock clock;
  httplib::Server server;
  cyclops::apps::AddRoutes(server, center, clock, foxglove_url);
  if (!server.bind_to_port(host, port)) {
    std::fprintf(stderr, "cyclops-center: cannot listen on %s\n", o.listen.c_str());
    return 3;
  }
  std::thread http([&] { server.listen_after_bind(); });
  std::printf("cyclops-center: domain %u, dashboard on http://%s\n", o.domain_id, o.listen.c_str());
  std::fflush(stdout);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const auto start = clock.Now();
  while (!g_stop) {
    const auto now = clock.Now();
    if (o.duration_s > 0.0 && now - start >= std::chrono::duration<double>(o.duration_s)) {
      break;
    }
    // Every event on the console too, for a log of the run.
    for (const std::string& text : center.Tick(now, cyclops::comms::platoon::WallClockNs())) {
      std::printf("event: %s\n", text.c_str());
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  server.stop();
  http.join();
  center.ShowTo(nullptr);
  if (foxglove) {
    foxglove->Stop();
  }
  return 0;
}

// The command line's verbs: one request to a running centre.
int Request(const std::string& url, const std::string& method, const std::string& path,
            const nlohmann::json& body, bool print_json) {
  httplib::Client client(url);
  client.set_connection_timeout(2, 0);
  client.set_read_timeout(2, 0);
  const httplib::Result r =
      method == "GET" ? client.Get(path)
                      : client.Post(path, body.is_null() ? "" : body.dump(), "application/json");
  if (!r) {
    std::fprintf(stderr,
                 "cyclops-center: no centre at %s (%s); start one with `cyclops-center serve`\n",
                 url.c_str(), httplib::to_string(r.error()).c_str());
    return 3;
  }
  const nlohmann::json reply = nlohmann::json::parse(r->body, nullptr, false);
  if (r->status != 200) {
    std::fprintf(stderr, "cyclops-center: %s\n",
                 reply.is_object() && reply.contains("error")
                     ? reply["error"].get<std::string>().c_str()
                     : r->body.c_str());
    return 2;
  }
  if (print_json || path != "/api/status") {
    std::printf("%s\n", reply.dump(2).c_str());
    return 0;
  }
  std::printf("targets: %.2f m/s, gap %.2f m%s\n", reply["targets"]["speed_mps"].get<double>(),
              reply["targets"]["gap_m"].get<double>(),
              reply["emergency_stop"].get<bool>() ? ", EMERGENCY STOP" : "");
  std::printf("%-5s %-15s %9s %8s %14s %8s  %s\n", "truck", "mode", "speed_mps", "gap_m",
              "lane_offset_cm", "age_ms", "faults");
  for (const auto& t : reply["trucks"]) {
    // The offset from the lane centre at the rear axle; "-" while the truck has no lane.
    char offset[32] = "-";
    if (t["lane_offset_m"].is_number()) {
      std::snprintf(offset, sizeof offset, "%.1f", 100.0 * t["lane_offset_m"].get<double>());
    }
    std::printf("%-5s %-15s %9.2f %8.2f %14s %8.0f  %s%s\n", t["name"].get<std::string>().c_str(),
                t["mode"].get<std::string>().c_str(), t["speed_mps"].get<double>(),
                t["gap_m"].get<double>(), offset, 1000.0 * t["age_s"].get<double>(),
                t["faults"].get<std::string>().c_str(), t["stale"].get<bool>() ? " (stale)" : "");
  }
  return 0;
}

int Main(int argc, char** argv) {
  CLI::App app{
      "The platoon's control centre: targets, emergency stop and a live view of every "
      "truck (web dashboard).",
      "cyclops-center"};
  app.require_subcommand(1);
  ServeOptions serve;
  CLI::App* s =
      app.add_subcommand("serve", "Run the centre: the platoon network and the dashboard");
  s->add_option("--listen", serve.listen, "HOST:PORT of the dashboard and API")
      ->capture_default_str();
  s->add_option("--dds-domain", serve.domain_id, "The platoon's DDS domain, 0..232")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  s->add_option("--dds-config", serve.dds_config,
                "A Cyclone DDS configuration file (default: loopback only)")
      ->check(CLI::ExistingFile);
  s->add_option("--credentials", serve.credentials,
                "The platoon's credentials (scripts/platoon-credentials.sh): join the secured "
                "platoon, show only authentic trucks")
      ->check(CLI::ExistingDirectory);
  s->add_option("--speed", serve.center.speed_mps, "Initial target speed, m/s")
      ->capture_default_str();
  s->add_option("--gap", serve.center.gap_m, "Initial target gap, m")->capture_default_str();
  s->add_option("--rate", serve.center.rate_hz, "Commands per second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 100.0));
  s->add_option("--duration", serve.duration_s, "Stop after this many seconds (0: on a signal)")
      ->check(CLI::NonNegativeNumber);
  s->add_option("--foxglove", serve.foxglove,
                "HOST:PORT of the live Foxglove server (foxglove.websocket.v1; the dashboard "
                "reads it too), or off")
      ->capture_default_str();
  s->add_flag("--foxglove-commands", serve.foxglove_commands,
              "Offer the targets and the e-stop as Foxglove services on a non-loopback address "
              "(anyone who reaches it may then command the platoon)");
  s->add_option("--track", serve.track,
                "The track's file (config/tracks/*.yaml): its lines on the map and in Foxglove")
      ->check(CLI::ExistingFile);

  std::string url = "http://127.0.0.1:8470";
  double speed = -1.0;
  double gap = -1.0;
  bool json = false;
  CLI::App* set = app.add_subcommand("set", "Set the target speed and/or gap");
  set->add_option("--speed", speed, "Target speed, m/s");
  set->add_option("--gap", gap, "Target gap, m");
  CLI::App* estop = app.add_subcommand("estop", "Emergency-stop the platoon");
  CLI::App* clear = app.add_subcommand("clear", "Clear the emergency stop");
  CLI::App* status = app.add_subcommand("status", "Every truck's mode, speed, gap and faults");
  status->add_flag("--json", json, "The API's JSON as it is");
  for (CLI::App* verb : {set, estop, clear, status}) {
    verb->add_option("--url", url, "The running centre")->capture_default_str();
  }
  CLI11_PARSE(app, argc, argv);

  if (s->parsed()) {
    return Serve(serve);
  }
  if (set->parsed()) {
    nlohmann::json body = nlohmann::json::object();
    if (speed >= 0.0) {
      body["speed_mps"] = speed;
    }
    if (gap >= 0.0) {
      body["gap_m"] = gap;
    }
    if (body.empty()) {
      std::fprintf(stderr, "cyclops-center set: --speed and/or --gap\n");
      return 2;
    }
    return Request(url, "POST", "/api/targets", body, false);
  }
  if (estop->parsed()) {
    return Request(url, "POST", "/api/estop", nullptr, false);
  }
  if (clear->parsed()) {
    return Request(url, "POST", "/api/clear", nullptr, false);
  }
  return Request(url, "GET", "/api/status", nullptr, json);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cyclops-center: %s\n", e.what());
  }
  return 1;
}
