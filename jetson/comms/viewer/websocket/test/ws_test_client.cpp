#include "ws_test_client.hpp"

#include <boost/asio/buffer.hpp>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/http/field.hpp>

namespace cyclops::comms::viewer::testing {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;

std::optional<MessageData> ParseMessageData(const Received& message) {
  const std::string& d = message.data;
  if (!message.binary || d.size() < 13 || d[0] != 0x01) {
    return std::nullopt;
  }
  MessageData out;
  for (std::size_t i = 0; i < 4; ++i) {
    out.subscription_id |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(d[1 + i]))
                           << (8 * i);
  }
  for (std::size_t i = 0; i < 8; ++i) {
    out.timestamp_ns |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(d[5 + i])) << (8 * i);
  }
  out.payload = d.substr(13);
  return out;
}

TestClient::TestClient() : ws_(io_) {}

TestClient::~TestClient() {
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().close(ignored);
}

std::unique_ptr<TestClient> TestClient::Connect(std::uint16_t port, const ConnectOptions& options,
                                                beast::error_code& ec) {
  std::unique_ptr<TestClient> client(new TestClient());
  auto& socket = beast::get_lowest_layer(client->ws_).socket();
  socket.open(asio::ip::tcp::v4(), ec);
  if (!ec && options.receive_buffer_bytes > 0) {
    socket.set_option(asio::socket_base::receive_buffer_size(options.receive_buffer_bytes), ec);
  }
  if (!ec) {
    socket.connect({asio::ip::make_address("127.0.0.1"), port}, ec);
  }
  if (!ec) {
    socket.set_option(asio::ip::tcp::no_delay(true), ec);
  }
  if (ec) {
    return nullptr;
  }
  if (options.offer_subprotocol) {
    client->ws_.set_option(websocket::stream_base::decorator([](websocket::request_type& req) {
      req.set(beast::http::field::sec_websocket_protocol, "other.v2, foxglove.websocket.v1");
    }));
  }
  websocket::response_type response;
  client->ws_.handshake(response, "127.0.0.1:" + std::to_string(port), "/", ec);
  if (ec) {
    return nullptr;
  }
  client->accepted_subprotocol_ = std::string(response[beast::http::field::sec_websocket_protocol]);
  return client;
}

void TestClient::ReadLoop() {
  reading_ = true;
  ws_.async_read(buffer_, [this](beast::error_code ec, std::size_t) {
    reading_ = false;
    if (ec) {
      closed_ = true;
      return;
    }
    received_.push_back({ws_.got_binary(), beast::buffers_to_string(buffer_.cdata())});
    buffer_.consume(buffer_.size());
    ReadLoop();
  });
}

std::optional<Received> TestClient::Next(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (received_.empty() && !closed_ && std::chrono::steady_clock::now() < deadline) {
    if (!reading_) {
      ReadLoop();
    }
    io_.restart();
    io_.run_one_until(deadline);
  }
  if (received_.empty()) {
    return std::nullopt;
  }
  Received message = std::move(received_.front());
  received_.pop_front();
  return message;
}

nlohmann::json TestClient::NextJson(std::chrono::milliseconds timeout) {
  const auto message = Next(timeout);
  if (!message || message->binary) {
    return nullptr;
  }
  return nlohmann::json::parse(message->data, nullptr, false);
}

void TestClient::SendText(const std::string& text) {
  Send(false, text.data(), text.size());
}

void TestClient::SendBinary(const std::vector<std::uint8_t>& bytes) {
  Send(true, bytes.data(), bytes.size());
}

// Asynchronously, beside the pending read, and waited for: Beast takes one read and one
// write at a time, not a blocking write beside an asynchronous read.
void TestClient::Send(bool binary, const void* data, std::size_t size) {
  ws_.binary(binary);
  bool done = false;
  ws_.async_write(asio::buffer(data, size), [&](beast::error_code ec, std::size_t) {
    done = true;
    closed_ = closed_ || ec;
  });
  while (!done) {
    io_.restart();
    io_.run_one();
  }
}

}  // namespace cyclops::comms::viewer::testing
