// What Write() costs the caller (the centre's or the simulator's loop), and how many messages a
// local viewer receives per second: 200-byte JSON states, as a truck's state is.
//   BENCH foxglove_write_unsubscribed <ns> ns/write
//   BENCH foxglove_write_one_subscriber <ns> ns/write
//   BENCH foxglove_delivered_one_subscriber <rate> msg/s
//   BENCH foxglove_write_stalled_subscriber <ns> ns/write   (a viewer that reads nothing)

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "cyclops/comms/viewer/foxglove_server.hpp"
#include "ws_test_client.hpp"

namespace {

using cyclops::comms::viewer::ChannelId;
using cyclops::comms::viewer::FoxgloveServer;
using cyclops::comms::viewer::testing::ConnectOptions;
using cyclops::comms::viewer::testing::TestClient;
using Clock = std::chrono::steady_clock;

constexpr int kWrites = 200'000;

double NsPerWrite(FoxgloveServer& server, ChannelId channel, const std::vector<std::uint8_t>& m) {
  const auto start = Clock::now();
  for (int i = 0; i < kWrites; ++i) {
    server.Write(channel, i, i, m);
  }
  return std::chrono::duration<double, std::nano>(Clock::now() - start).count() / kWrites;
}

std::unique_ptr<TestClient> Subscribed(FoxgloveServer& server, ChannelId channel,
                                       std::uint64_t subscriptions, ConnectOptions options) {
  boost::beast::error_code ec;
  auto client = TestClient::Connect(server.port(), options, ec);
  if (!client) {
    std::fprintf(stderr, "bench_foxglove_write: connect: %s\n", ec.message().c_str());
    std::exit(1);
  }
  client->SendJson(
      {{"op", "subscribe"}, {"subscriptions", {{{"id", subscriptions}, {"channelId", channel}}}}});
  while (server.stats().subscriptions < subscriptions) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return client;
}

}  // namespace

int main() {
  cyclops::comms::viewer::FoxgloveServerOptions options;
  options.port = 0;
  auto started = FoxgloveServer::Start(options);
  if (!started.ok()) {
    std::fprintf(stderr, "bench_foxglove_write: %s\n", started.status().message().c_str());
    return 1;
  }
  FoxgloveServer& server = **started;
  cyclops::comms::viewer::ChannelSpec spec;
  spec.topic = "/bench/state";
  const ChannelId channel = server.AddChannel(spec);
  const std::string text = R"({"id":"FV1","mode":"NORMAL","speed_mps":0.812,"gap_m":0.8123,)"
                           R"("pose":{"x_m":1.234,"y_m":-0.5,"yaw_rad":0.01},"faults":[],)"
                           R"("lidar_age_s":0.02,"camera_age_s":0.033,"target_speed_mps":0.8})";
  const std::vector<std::uint8_t> message(text.begin(), text.end());

  std::printf("BENCH foxglove_write_unsubscribed %.1f ns/write\n",
              NsPerWrite(server, channel, message));

  auto reader = Subscribed(server, channel, 1, {});
  std::uint64_t received = 0;
  std::thread drain([&] {
    while (reader->Next(std::chrono::milliseconds(500))) {
      ++received;
    }
  });
  const auto start = Clock::now();
  const double one = NsPerWrite(server, channel, message);
  drain.join();  // ends half a second after the last message
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count() - 0.5;
  std::printf("BENCH foxglove_write_one_subscriber %.1f ns/write\n", one);
  std::printf("BENCH foxglove_delivered_one_subscriber %.0f msg/s\n",
              static_cast<double>(received) / seconds);
  std::printf("# delivered %llu of %d, dropped %llu\n", static_cast<unsigned long long>(received),
              kWrites, static_cast<unsigned long long>(server.stats().messages_dropped));
  reader.reset();
  while (server.stats().subscriptions > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }

  ConnectOptions stalled;
  stalled.receive_buffer_bytes = 4096;
  auto idle = Subscribed(server, channel, 1, stalled);
  std::printf("BENCH foxglove_write_stalled_subscriber %.1f ns/write\n",
              NsPerWrite(server, channel, message));
  return 0;
}
