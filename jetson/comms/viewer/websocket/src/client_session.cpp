#include "client_session.hpp"

#include <array>
#include <boost/asio/buffer.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <chrono>
#include <string>

namespace cyclops::comms::viewer::foxglove {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;

// A client that connects and never finishes its upgrade request holds a socket this long.
constexpr auto kRequestTimeout = std::chrono::seconds(10);
// Subscriptions and service calls are small; this bounds what one client message can cost.
constexpr std::size_t kMaxClientMessageBytes = 4 << 20;

}  // namespace

ClientSession::ClientSession(asio::ip::tcp::socket socket, SessionHost& host,
                             std::size_t max_queued_bytes)
    : ws_(std::move(socket)),
      executor_(ws_.get_executor()),
      host_(host),
      queue_(max_queued_bytes) {}

void ClientSession::Start() {
  beast::get_lowest_layer(ws_).expires_after(kRequestTimeout);
  http::async_read(
      ws_.next_layer(), http_buffer_, request_,
      [self = shared_from_this()](beast::error_code ec, std::size_t) { self->OnRequest(ec); });
}

void ClientSession::OnRequest(beast::error_code ec) {
  if (ec) {
    Finish();
    return;
  }
  if (!websocket::is_upgrade(request_)) {
    Refuse(http::status::upgrade_required, "this is a Foxglove WebSocket server (" +
                                               std::string(kSubprotocol) +
                                               "): connect with a WebSocket client\n");
    return;
  }
  bool offered = false;
  const auto [first, last] = request_.equal_range(http::field::sec_websocket_protocol);
  for (auto field = first; field != last; ++field) {
    offered = offered || OffersSubprotocol({field->value().data(), field->value().size()});
  }
  if (!offered) {
    Refuse(http::status::bad_request, "this server speaks only the WebSocket subprotocol " +
                                          std::string(kSubprotocol) + ": offer it\n");
    return;
  }
  beast::get_lowest_layer(ws_).expires_never();
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& response) {
    response.set(http::field::sec_websocket_protocol, std::string(kSubprotocol));
    response.set(http::field::server, "cyclops");
  }));
  ws_.read_message_max(kMaxClientMessageBytes);
  // One frame per message: Foxglove's clients take whole messages, and it saves a copy.
  ws_.auto_fragment(false);
  ws_.async_accept(request_,
                   [self = shared_from_this()](beast::error_code e) { self->OnAccept(e); });
}

void ClientSession::Refuse(http::status status, std::string_view reason) {
  refusal_ = {status, request_.version()};
  refusal_.set(http::field::server, "cyclops");
  refusal_.set(http::field::content_type, "text/plain");
  refusal_.keep_alive(false);
  refusal_.body() = std::string(reason);
  refusal_.prepare_payload();
  host_.OnRefused();
  http::async_write(
      ws_.next_layer(), refusal_,
      [self = shared_from_this()](beast::error_code, std::size_t) { self->Finish(); });
}

void ClientSession::OnAccept(beast::error_code ec) {
  if (ec) {
    Finish();
    return;
  }
  host_.OnOpen(shared_from_this());
  ReadNext();
}

void ClientSession::ReadNext() {
  ws_.async_read(read_buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    self->OnRead(ec);
  });
}

void ClientSession::OnRead(beast::error_code ec) {
  if (ec) {
    Finish();
    return;
  }
  const auto data = read_buffer_.cdata();
  const auto* bytes = static_cast<const std::uint8_t*>(data.data());
  if (ws_.got_text()) {
    host_.OnText(shared_from_this(),
                 std::string_view(reinterpret_cast<const char*>(bytes), data.size()));
  } else {
    host_.OnBinary(shared_from_this(), std::span(bytes, data.size()));
  }
  read_buffer_.consume(read_buffer_.size());
  ReadNext();
}

SendResult ClientSession::Send(OutFrame frame) {
  std::lock_guard lock(mutex_);
  if (closed_) {
    return SendResult::kClosed;
  }
  switch (queue_.Push(std::move(frame))) {
    case PushResult::kQueued:
      if (!writing_) {
        writing_ = true;
        asio::post(executor_, [self = shared_from_this()] { self->WriteNext(); });
      }
      return SendResult::kQueued;
    case PushResult::kDropped:
      return SendResult::kDropped;
    case PushResult::kOverflow:
      break;
  }
  closed_ = true;
  queue_.Clear();
  asio::post(executor_, [self = shared_from_this()] { self->Close(); });
  return SendResult::kClosed;
}

void ClientSession::WriteNext() {
  {
    std::lock_guard lock(mutex_);
    if (closed_ || queue_.empty()) {
      writing_ = false;
      return;
    }
    in_flight_ = queue_.front();
  }
  ws_.binary(in_flight_.binary);
  const std::array<asio::const_buffer, 2> buffers{
      asio::buffer(in_flight_.header.data(), in_flight_.header_bytes),
      asio::buffer(*in_flight_.body)};
  ws_.async_write(buffers, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    self->OnWrite(ec);
  });
}

void ClientSession::OnWrite(beast::error_code ec) {
  if (ec) {
    // The client went away mid-write: the pending read ends too, and with it the session.
    Close();
    return;
  }
  host_.OnSent(in_flight_);
  in_flight_ = {};
  {
    std::lock_guard lock(mutex_);
    if (closed_) {
      writing_ = false;
      return;
    }
    queue_.Pop();
    if (queue_.empty()) {
      writing_ = false;
      return;
    }
  }
  WriteNext();
}

void ClientSession::Close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
    queue_.Clear();
  }
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
  beast::get_lowest_layer(ws_).close();
}

void ClientSession::Finish() {
  if (finished_) {
    return;
  }
  finished_ = true;
  Close();
  host_.OnClosed(shared_from_this());
}

}  // namespace cyclops::comms::viewer::foxglove
