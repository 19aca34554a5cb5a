// A Foxglove WebSocket server with sample channels and a service, for checks from outside the
// process (tests/viewers/foxglove_live_check.mjs): /sample/state every 20 ms with a speed that
// changes, /sample/events every 200 ms, /sample/track once (latched), and /sample/set_speed.
//
//   usage: foxglove_sample_server [--host H] [--port N (0: any)] [--duration SECONDS]
// Prints "listening on PORT" when clients may connect; runs until SIGINT/SIGTERM or the
// duration has passed.

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "cyclops/comms/viewer/foxglove_server.hpp"

namespace {

using cyclops::comms::viewer::ChannelSpec;
using cyclops::comms::viewer::FoxgloveServer;
using cyclops::comms::viewer::FoxgloveServerOptions;
using nlohmann::json;

std::atomic<bool> g_stop{false};

void OnSignal(int) {
  g_stop = true;
}

ChannelSpec JsonChannel(std::string topic, std::string schema_name, const json& schema) {
  ChannelSpec spec;
  spec.topic = std::move(topic);
  spec.schema_name = std::move(schema_name);
  spec.schema = schema.dump();
  return spec;
}

void WriteJson(FoxgloveServer& server, cyclops::comms::viewer::ChannelId channel,
               std::int64_t time_ns, const json& message) {
  const std::string text = message.dump();
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(text.data());
  server.Write(channel, time_ns, time_ns, std::span(bytes, text.size()));
}

int Usage(const std::string& why) {
  std::cerr << "foxglove_sample_server: " << why
            << "\nusage: foxglove_sample_server [--host H] [--port N] [--duration SECONDS]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  FoxgloveServerOptions options;
  options.port = 0;
  options.name = "cyclops-sample";
  double duration_s = 0;  // 0: until killed
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << "usage: foxglove_sample_server [--host H] [--port N] [--duration SECONDS]\n";
      return 0;
    }
    if (i + 1 >= argc) {
      return Usage("missing value after " + arg);
    }
    const std::string value = argv[++i];
    char* end = nullptr;
    if (arg == "--host") {
      options.host = value;
    } else if (arg == "--port") {
      const long port = std::strtol(value.c_str(), &end, 10);
      if (*end != '\0' || port < 0 || port > 65535) {
        return Usage("--port takes 0..65535, not '" + value + "'");
      }
      options.port = static_cast<std::uint16_t>(port);
    } else if (arg == "--duration") {
      duration_s = std::strtod(value.c_str(), &end);
      if (*end != '\0' || !(duration_s >= 0)) {
        return Usage("--duration takes seconds >= 0, not '" + value + "'");
      }
    } else {
      return Usage("unknown option " + arg);
    }
  }

  auto started = FoxgloveServer::Start(options);
  if (!started.ok()) {
    std::cerr << "foxglove_sample_server: " << started.status().message() << "\n";
    return 1;
  }
  FoxgloveServer& server = **started;

  const json number = {{"type", "number"}};
  const auto state = server.AddChannel(JsonChannel(
      "/sample/state", "cyclops.SampleState",
      {{"type", "object"},
       {"properties", {{"t_s", number}, {"speed_mps", number}, {"target_speed_mps", number}}}}));
  const auto events = server.AddChannel(JsonChannel(
      "/sample/events", "cyclops.SampleEvent",
      {{"type", "object"}, {"properties", {{"seq", number}, {"text", {{"type", "string"}}}}}}));
  ChannelSpec track_spec =
      JsonChannel("/sample/track", "cyclops.SampleTrack",
                  {{"type", "object"}, {"properties", {{"length_m", number}}}});
  track_spec.latched = true;
  const auto track = server.AddChannel(track_spec);

  std::atomic<double> target_speed_mps{0.8};
  server.AddService({"/sample/set_speed", "cyclops.SetSpeed", "cyclops.SetSpeedRequest",
                     json({{"type", "object"}, {"properties", {{"speed_mps", number}}}}).dump(),
                     "cyclops.SetSpeedResponse",
                     json({{"type", "object"}, {"properties", {{"speed_mps", number}}}}).dump()},
                    [&](std::string_view request) -> cyclops::Result<std::string> {
                      const json body = json::parse(request, nullptr, false);
                      if (!body.is_object() || !body.contains("speed_mps") ||
                          !body["speed_mps"].is_number() || body["speed_mps"].get<double>() < 0 ||
                          body["speed_mps"].get<double>() > 2) {
                        return cyclops::Status(cyclops::StatusCode::kInvalidArgument,
                                               "set_speed takes {\"speed_mps\": 0..2}");
                      }
                      target_speed_mps = body["speed_mps"].get<double>();
                      return json({{"speed_mps", target_speed_mps.load()}}).dump();
                    });

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::cout << "listening on " << server.port() << std::endl;

  const auto start = std::chrono::steady_clock::now();
  const auto wall_ns = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
  };
  WriteJson(server, track, wall_ns(), {{"length_m", 12.5}});
  double speed_mps = 0;
  for (int tick = 0; !g_stop; ++tick) {
    const double t_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (duration_s > 0 && t_s >= duration_s) {
      break;
    }
    // Towards the target, with a ripple, so that consecutive states differ.
    speed_mps += 0.1 * (target_speed_mps - speed_mps);
    WriteJson(server, state, wall_ns(),
              {{"t_s", t_s},
               {"speed_mps", speed_mps + 0.01 * std::sin(t_s)},
               {"target_speed_mps", target_speed_mps.load()}});
    if (tick % 10 == 0) {
      WriteJson(server, events, wall_ns(), {{"seq", tick / 10}, {"text", "tick"}});
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto stats = server.stats();
  server.Stop();
  std::cout << "stopped: sent " << stats.messages_sent << ", dropped " << stats.messages_dropped
            << ", bad client messages " << stats.bad_client_messages << ", service calls "
            << stats.service_calls << std::endl;
  return 0;
}
