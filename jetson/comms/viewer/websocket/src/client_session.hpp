#pragma once

// One viewer's connection: the HTTP upgrade (refused unless the client offers the
// foxglove.websocket.v1 subprotocol), then a read loop handing each message to the server and
// a bounded queue written one message at a time. Everything but Send() runs on the server's
// io_context thread.

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/websocket/stream.hpp>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string_view>

#include "send_queue.hpp"

namespace cyclops::comms::viewer::foxglove {

class ClientSession;

// What a session tells the server; called on the io_context thread.
class SessionHost {
 public:
  virtual ~SessionHost() = default;
  virtual void OnOpen(const std::shared_ptr<ClientSession>& session) = 0;
  virtual void OnRefused() = 0;
  virtual void OnText(const std::shared_ptr<ClientSession>& session, std::string_view text) = 0;
  virtual void OnBinary(const std::shared_ptr<ClientSession>& session,
                        std::span<const std::uint8_t> bytes) = 0;
  virtual void OnSent(const OutFrame& frame) = 0;
  // Once per session, whether it was ever open or not.
  virtual void OnClosed(const std::shared_ptr<ClientSession>& session) = 0;
};

enum class SendResult { kQueued, kDropped, kClosed };

class ClientSession : public std::enable_shared_from_this<ClientSession> {
 public:
  ClientSession(boost::asio::ip::tcp::socket socket, SessionHost& host,
                std::size_t max_queued_bytes);

  void Start();
  // Any thread; never waits on the network. A control frame that overflows the queue closes
  // the session (the client is too far behind to follow the protocol).
  SendResult Send(OutFrame frame);
  // Ends the connection at once: its pending operations complete and OnClosed follows.
  void Close();

 private:
  void OnRequest(boost::beast::error_code ec);
  void Refuse(boost::beast::http::status status, std::string_view reason);
  void OnAccept(boost::beast::error_code ec);
  void ReadNext();
  void OnRead(boost::beast::error_code ec);
  void WriteNext();
  void OnWrite(boost::beast::error_code ec);
  void Finish();

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::asio::any_io_executor executor_;
  SessionHost& host_;
  boost::beast::flat_buffer http_buffer_;
  boost::beast::http::request<boost::beast::http::string_body> request_;
  boost::beast::http::response<boost::beast::http::string_body> refusal_;
  boost::beast::flat_buffer read_buffer_;
  OutFrame in_flight_;
  bool finished_ = false;  // io thread only

  std::mutex mutex_;  // guards what Send() touches from other threads
  SendQueue queue_;
  bool writing_ = false;
  bool closed_ = false;
};

}  // namespace cyclops::comms::viewer::foxglove
