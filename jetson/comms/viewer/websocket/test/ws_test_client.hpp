#pragma once

// A WebSocket client for the server's tests: Beast on its own io_context, run only while the
// test waits for something, so that a test decides when (and whether) the client reads.

#include <boost/asio/io_context.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/websocket/stream.hpp>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cyclops::comms::viewer::testing {

struct Received {
  bool binary = false;
  std::string data;
};

// A Message Data's fields, from its bytes.
struct MessageData {
  std::uint32_t subscription_id = 0;
  std::uint64_t timestamp_ns = 0;
  std::string payload;
};
std::optional<MessageData> ParseMessageData(const Received& message);

struct ConnectOptions {
  bool offer_subprotocol = true;
  int receive_buffer_bytes = 0;  // 0: the system's
};

class TestClient {
 public:
  // The handshake's error (e.g. upgrade_declined) or a connected client.
  static std::unique_ptr<TestClient> Connect(std::uint16_t port, const ConnectOptions& options,
                                             boost::beast::error_code& ec);
  ~TestClient();

  // The subprotocol the server's handshake answer named.
  const std::string& accepted_subprotocol() const { return accepted_subprotocol_; }

  // The next message, or none within the timeout (or after the connection closed).
  std::optional<Received> Next(std::chrono::milliseconds timeout = std::chrono::seconds(5));
  // The next text message, parsed (a null json if none came, or it was binary).
  nlohmann::json NextJson(std::chrono::milliseconds timeout = std::chrono::seconds(5));
  bool closed() const { return closed_; }

  void SendText(const std::string& text);
  void SendBinary(const std::vector<std::uint8_t>& bytes);
  void SendJson(const nlohmann::json& message) { SendText(message.dump()); }

 private:
  TestClient();
  void ReadLoop();
  void Send(bool binary, const void* data, std::size_t size);

  boost::asio::io_context io_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
  std::deque<Received> received_;
  std::string accepted_subprotocol_;
  bool reading_ = false;
  bool closed_ = false;
};

}  // namespace cyclops::comms::viewer::testing
