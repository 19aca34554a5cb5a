// The server over real sockets on 127.0.0.1, with a Beast client standing in for Foxglove.

#include "cyclops/comms/viewer/foxglove_server.hpp"

#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/websocket/error.hpp>
#include <chrono>
#include <functional>
#include <thread>

#include "ws_test_client.hpp"

namespace cyclops::comms::viewer {
namespace {

using nlohmann::json;
using testing::ConnectOptions;
using testing::ParseMessageData;
using testing::TestClient;

std::unique_ptr<FoxgloveServer> StartServer(FoxgloveServerOptions options = {}) {
  options.port = 0;
  auto server = FoxgloveServer::Start(options);
  EXPECT_TRUE(server.ok()) << server.status().message();
  return server.ok() ? std::move(*server) : nullptr;
}

ChannelSpec Channel(std::string topic, bool latched = false) {
  ChannelSpec spec;
  spec.topic = std::move(topic);
  spec.schema_name = "test.Sample";
  spec.schema = R"({"type":"object"})";
  spec.latched = latched;
  return spec;
}

std::vector<std::uint8_t> Bytes(std::string_view text) {
  return {text.begin(), text.end()};
}

// Polls for a state the server reaches on its own thread.
bool WaitFor(const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

std::unique_ptr<TestClient> Connect(const FoxgloveServer& server, ConnectOptions options = {}) {
  boost::beast::error_code ec;
  auto client = TestClient::Connect(server.port(), options, ec);
  EXPECT_FALSE(ec) << ec.message();
  return client;
}

// Connects and reads serverInfo, and the advertisement when there are channels.
std::unique_ptr<TestClient> ConnectAndGreet(const FoxgloveServer& server, bool has_channels) {
  auto client = Connect(server);
  if (!client) {
    return nullptr;
  }
  EXPECT_EQ(client->NextJson()["op"], "serverInfo");
  if (has_channels) {
    EXPECT_EQ(client->NextJson()["op"], "advertise");
  }
  return client;
}

void Subscribe(TestClient& client, std::uint32_t id, ChannelId channel) {
  client.SendJson({{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel}}}}});
}

TEST(FoxgloveServer, HandshakeNamesTheSubprotocolThenServerInfoAndAdvertise) {
  FoxgloveServerOptions options;
  options.name = "test-server";
  auto server = StartServer(options);
  ASSERT_TRUE(server);
  const ChannelId state = server->AddChannel(Channel("/lv/state"));
  const ChannelId events = server->AddChannel(Channel("/events"));

  auto client = Connect(*server);
  ASSERT_TRUE(client);
  EXPECT_EQ(client->accepted_subprotocol(), "foxglove.websocket.v1");
  const json info = client->NextJson();
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "test-server");
  EXPECT_EQ(info["capabilities"], json::array());
  EXPECT_TRUE(info["sessionId"].is_string());
  const json advertise = client->NextJson();
  EXPECT_EQ(advertise["op"], "advertise");
  ASSERT_EQ(advertise["channels"].size(), 2u);
  EXPECT_EQ(advertise["channels"][0]["id"], state);
  EXPECT_EQ(advertise["channels"][0]["topic"], "/lv/state");
  EXPECT_EQ(advertise["channels"][1]["id"], events);
  EXPECT_EQ(advertise["channels"][1]["schemaName"], "test.Sample");
  EXPECT_TRUE(WaitFor([&] { return server->stats().clients_connected == 1; }));
}

TEST(FoxgloveServer, RefusesAClientThatDoesNotOfferTheSubprotocol) {
  auto server = StartServer();
  ASSERT_TRUE(server);
  boost::beast::error_code ec;
  ConnectOptions options;
  options.offer_subprotocol = false;
  auto refused = TestClient::Connect(server->port(), options, ec);
  EXPECT_FALSE(refused);
  EXPECT_EQ(ec, boost::beast::websocket::error::upgrade_declined) << ec.message();
  EXPECT_EQ(server->stats().clients_refused, 1u);
  EXPECT_EQ(server->stats().clients_connected, 0u);
  // The server still takes a client that does.
  EXPECT_TRUE(ConnectAndGreet(*server, false));
}

TEST(FoxgloveServer, SubscriptionGetsEachWriteWithItsIdAndTimestamp) {
  auto server = StartServer();
  ASSERT_TRUE(server);
  const ChannelId channel = server->AddChannel(Channel("/lv/state"));
  auto client = ConnectAndGreet(*server, true);
  ASSERT_TRUE(client);
  Subscribe(*client, 7, channel);
  ASSERT_TRUE(WaitFor([&] { return server->stats().subscriptions == 1; }));

  const auto payload = Bytes(R"({"speed_mps":0.5})");
  server->Write(channel, 1'234'567'890'123, 1'234'567'890'999, payload);
  const auto message = client->Next();
  ASSERT_TRUE(message);
  const auto data = ParseMessageData(*message);
  ASSERT_TRUE(data);
  EXPECT_EQ(data->subscription_id, 7u);
  EXPECT_EQ(data->timestamp_ns, 1'234'567'890'123u);
  EXPECT_EQ(data->payload, R"({"speed_mps":0.5})");
  EXPECT_TRUE(WaitFor([&] { return server->stats().messages_sent == 1; }));
}

TEST(FoxgloveServer, UnsubscribeStopsTheMessages) {
  auto server = StartServer();
  ASSERT_TRUE(server);
  const ChannelId a = server->AddChannel(Channel("/a"));
  const ChannelId b = server->AddChannel(Channel("/b"));
  auto client = ConnectAndGreet(*server, true);
  ASSERT_TRUE(client);
  Subscribe(*client, 1, a);
  Subscribe(*client, 2, b);
  ASSERT_TRUE(WaitFor([&] { return server->stats().subscriptions == 2; }));
  server->Write(a, 1, 1, Bytes("a1"));
  auto first = client->Next();
  ASSERT_TRUE(first);
  EXPECT_EQ(ParseMessageData(*first)->payload, "a1");

  client->SendJson({{"op", "unsubscribe"}, {"subscriptionIds", {1}}});
  ASSERT_TRUE(WaitFor([&] { return server->stats().subscriptions == 1; }));
  server->Write(a, 2, 2, Bytes("a2"));
  server->Write(b, 3, 3, Bytes("b3"));
  // One client's messages keep their order: had a2 gone out, it would come before b3.
  const auto next = client->Next();
  ASSERT_TRUE(next);
  const auto data = ParseMessageData(*next);
  ASSERT_TRUE(data);
  EXPECT_EQ(data->subscription_id, 2u);
  EXPECT_EQ(data->payload, "b3");
}

TEST(FoxgloveServer, LatchedChannelSendsItsLastMessageToALateSubscriber) {
  auto server = StartServer();
  ASSERT_TRUE(server);
  const ChannelId track = server->AddChannel(Channel("/track", /*latched=*/true));
  const ChannelId state = server->AddChannel(Channel("/state"));
  server->Write(track, 10, 10, Bytes("lines v1"));
  server->Write(track, 20, 20, Bytes("lines v2"));
  server->Write(state, 30, 30, Bytes("stale state"));

  auto client = ConnectAndGreet(*server, true);
  ASSERT_TRUE(client);
  Subscribe(*client, 5, state);
  Subscribe(*client, 3, track);
  const auto latched = client->Next();
  ASSERT_TRUE(latched);
  const auto data = ParseMessageData(*latched);
  ASSERT_TRUE(data);
  EXPECT_EQ(data->subscription_id, 3u);
  EXPECT_EQ(data->timestamp_ns, 20u);
  EXPECT_EQ(data->payload, "lines v2");
  // The unlatched channel's earlier message is not replayed: the next one is a new write.
  server->Write(state, 40, 40, Bytes("fresh state"));
  const auto fresh = client->Next();
  ASSERT_TRUE(fresh);
  EXPECT_EQ(ParseMessageData(*fresh)->payload, "fresh state");
}

TEST(FoxgloveServer, ChannelAddedLaterIsAdvertisedToConnectedClients) {
  auto server = StartServer();
  ASSERT_TRUE(server);
  server->AddChannel(Channel("/first"));
  auto client = ConnectAndGreet(*server, true);
  ASSERT_TRUE(client);
  ASSERT_TRUE(WaitFor([&] { return server->stats().clients_connected == 1; }));
  const ChannelId later = server->AddChannel(Channel("/later"));
  const json advertise = client->NextJson();
  EXPECT_EQ(advertise["op"], "advertise");
  ASSERT_EQ(advertise["channels"].size(), 1u);
  EXPECT_EQ(advertise["channels"][0]["id"], later);
  EXPECT_EQ(advertise["channels"][0]["topic"], "/later");
  // And it can be subscribed to.
  Subscribe(*client, 1, later);
  ASSERT_TRUE(WaitFor([&] { return server->stats().subscriptions == 1; }));
  server->Write(later, 1, 1, Bytes("x"));
  const auto message = client->Next();
  ASSERT_TRUE(message);
  EXPECT_EQ(ParseMessageData(*message)->payload, "x");
}

TEST(FoxgloveServer, BadClientMessagesGetAnErrorStatusAndAreCounted) {
  auto server = StartServer();
  ASSERT_TRUE(server);
  const ChannelId channel = server->AddChannel(Channel("/a"));
  auto client = ConnectAndGreet(*server, true);
  ASSERT_TRUE(client);

  const auto expect_error = [&](std::uint64_t count) {
    const json status = client->NextJson();
    EXPECT_EQ(status["op"], "status");
    EXPECT_EQ(status["level"], 2);
    EXPECT_FALSE(status["message"].get<std::string>().empty());
    EXPECT_EQ(server->stats().bad_client_messages, count);
    return status["message"].get<std::string>();
  };
  client->SendText("{oops");
  EXPECT_NE(expect_error(1).find("JSON"), std::string::npos);
  client->SendJson({{"op", "getParameters"}, {"parameterNames", json::array()}});
  EXPECT_NE(expect_error(2).find("getParameters"), std::string::npos);
  Subscribe(*client, 1, 999);
  EXPECT_NE(expect_error(3).find("999"), std::string::npos);
  Subscribe(*client, 1, channel);
  Subscribe(*client, 1, channel);
  EXPECT_NE(expect_error(4).find("already"), std::string::npos);
  client->SendJson({{"op", "unsubscribe"}, {"subscriptionIds", {42}}});
  EXPECT_NE(expect_error(5).find("42"), std::string::npos);
  client->SendBinary({0x02, 1, 2});
  expect_error(6);

  // The connection survived all of it.
  server->Write(channel, 1, 1, Bytes("still here"));
  const auto message = client->Next();
  ASSERT_TRUE(message);
  EXPECT_EQ(ParseMessageData(*message)->payload, "still here");
}

std::vector<std::uint8_t> ServiceCall(std::uint32_t service, std::uint32_t call,
                                      std::string_view encoding, std::string_view data) {
  std::vector<std::uint8_t> bytes = {0x02};
  for (std::uint32_t v : {service, call, static_cast<std::uint32_t>(encoding.size())}) {
    for (int shift = 0; shift < 32; shift += 8) {
      bytes.push_back(static_cast<std::uint8_t>(v >> shift));
    }
  }
  bytes.insert(bytes.end(), encoding.begin(), encoding.end());
  bytes.insert(bytes.end(), data.begin(), data.end());
  return bytes;
}

TEST(FoxgloveServer, ServiceCallsAnswerWithTheHandlersResponseOrFailure) {
  auto server = StartServer();
  ASSERT_TRUE(server);
  server->AddService({"/echo", "test.Echo", "test.EchoRequest", "{}", "test.EchoResponse", "{}"},
                     [](std::string_view request) -> Result<std::string> {
                       return "{\"echo\":" + std::string(request) + "}";
                     });
  server->AddService({"/refuse", "test.Refuse", "", "", "", ""},
                     [](std::string_view) -> Result<std::string> {
                       return Status(StatusCode::kFailedPrecondition, "the platoon is stopped");
                     });
  auto client = Connect(*server);
  ASSERT_TRUE(client);
  const json info = client->NextJson();
  EXPECT_EQ(info["capabilities"], json::array({"services"}));
  const json services = client->NextJson();
  ASSERT_EQ(services["op"], "advertiseServices");
  ASSERT_EQ(services["services"].size(), 2u);
  EXPECT_EQ(services["services"][0]["name"], "/echo");
  const std::uint32_t echo = services["services"][0]["id"];
  const std::uint32_t refuse = services["services"][1]["id"];

  client->SendBinary(ServiceCall(echo, 77, "json", R"({"x":1})"));
  const auto response = client->Next();
  ASSERT_TRUE(response);
  ASSERT_TRUE(response->binary);
  // Laid out as the request, with the response's opcode.
  auto expected = ServiceCall(echo, 77, "json", R"({"echo":{"x":1}})");
  expected[0] = 0x03;
  EXPECT_EQ(response->data, std::string(expected.begin(), expected.end()));

  client->SendBinary(ServiceCall(refuse, 78, "json", "{}"));
  const json failure = client->NextJson();
  EXPECT_EQ(failure["op"], "serviceCallFailure");
  EXPECT_EQ(failure["serviceId"], refuse);
  EXPECT_EQ(failure["callId"], 78);
  EXPECT_EQ(failure["message"], "the platoon is stopped");

  client->SendBinary(ServiceCall(99, 79, "json", "{}"));
  const json unknown = client->NextJson();
  EXPECT_EQ(unknown["op"], "serviceCallFailure");
  EXPECT_EQ(unknown["callId"], 79);
  EXPECT_EQ(server->stats().service_calls, 2u);
  EXPECT_EQ(server->stats().bad_client_messages, 1u);
}

TEST(FoxgloveServer, SlowClientsMessagesBeyondTheCapAreDroppedAndCounted) {
  FoxgloveServerOptions options;
  options.max_queued_bytes_per_client = 64 << 10;
  auto server = StartServer(options);
  ASSERT_TRUE(server);
  const ChannelId channel = server->AddChannel(Channel("/flood"));
  ConnectOptions slow;
  slow.receive_buffer_bytes = 4096;
  auto client = Connect(*server, slow);
  ASSERT_TRUE(client);
  Subscribe(*client, 1, channel);  // and never reads again
  ASSERT_TRUE(WaitFor([&] { return server->stats().subscriptions == 1; }));

  // 32 MiB into a client that takes none of it: a Write() that waited on the network would
  // never return here.
  constexpr int kWrites = 2000;
  const std::vector<std::uint8_t> payload(16 << 10, 0x5a);
  for (int i = 0; i < kWrites; ++i) {
    server->Write(channel, i, i, payload);
  }
  const FoxgloveServerStats stats = server->stats();
  // The socket's buffers take a few MiB (loopback's autotuning), the queue 64 KiB; the rest
  // is dropped.
  EXPECT_GT(stats.messages_dropped, kWrites / 2u);
  EXPECT_LE(stats.messages_dropped + stats.messages_sent, std::uint64_t{kWrites});

  // The server still serves others.
  EXPECT_TRUE(ConnectAndGreet(*server, true));
}

TEST(FoxgloveServer, SurvivesAClientVanishingMidWrite) {
  auto server = StartServer();
  ASSERT_TRUE(server);
  const ChannelId channel = server->AddChannel(Channel("/big"));
  auto client = ConnectAndGreet(*server, true);
  ASSERT_TRUE(client);
  Subscribe(*client, 1, channel);
  ASSERT_TRUE(WaitFor([&] { return server->stats().subscriptions == 1; }));
  const std::vector<std::uint8_t> payload(256 << 10, 1);
  for (int i = 0; i < 40; ++i) {
    server->Write(channel, i, i, payload);
  }
  client.reset();  // gone, with most of it unread
  for (int i = 0; i < 40; ++i) {
    server->Write(channel, i, i, payload);
  }
  EXPECT_TRUE(WaitFor([&] { return server->stats().clients_connected == 0; }));
  EXPECT_EQ(server->stats().subscriptions, 0u);
  EXPECT_TRUE(ConnectAndGreet(*server, true));
}

TEST(FoxgloveServer, StopReturnsWithClientsConnected) {
  auto server = StartServer();
  ASSERT_TRUE(server);
  const ChannelId channel = server->AddChannel(Channel("/a"));
  // One open and reading, one subscribed that never reads, one that never finishes its
  // upgrade request.
  auto reader = ConnectAndGreet(*server, true);
  ASSERT_TRUE(reader);
  ConnectOptions slow;
  slow.receive_buffer_bytes = 4096;
  auto stalled = Connect(*server, slow);
  ASSERT_TRUE(stalled);
  Subscribe(*stalled, 1, channel);
  ASSERT_TRUE(WaitFor([&] { return server->stats().subscriptions == 1; }));
  const std::vector<std::uint8_t> payload(64 << 10, 2);
  for (int i = 0; i < 200; ++i) {
    server->Write(channel, i, i, payload);
  }
  boost::asio::io_context io;
  boost::asio::ip::tcp::socket half_open(io);
  half_open.connect({boost::asio::ip::make_address("127.0.0.1"), server->port()});

  server->Stop();
  EXPECT_EQ(server->stats().clients_connected, 0u);
  EXPECT_FALSE(reader->Next(std::chrono::seconds(5)));
  EXPECT_TRUE(reader->closed());
  server->Write(channel, 1, 1, payload);  // after Stop(): ignored, no crash
  server->Stop();                         // and again: nothing to do
}

TEST(FoxgloveServer, StartNamesTheAddressItCouldNotBind) {
  auto first = StartServer();
  ASSERT_TRUE(first);
  FoxgloveServerOptions options;
  options.port = first->port();
  const auto second = FoxgloveServer::Start(options);
  ASSERT_FALSE(second.ok());
  EXPECT_NE(second.status().message().find("127.0.0.1:" + std::to_string(first->port())),
            std::string::npos)
      << second.status().message();

  options.host = "not an address";
  const auto bad_host = FoxgloveServer::Start(options);
  ASSERT_FALSE(bad_host.ok());
  EXPECT_NE(bad_host.status().message().find("not an address"), std::string::npos);
}

}  // namespace
}  // namespace cyclops::comms::viewer
