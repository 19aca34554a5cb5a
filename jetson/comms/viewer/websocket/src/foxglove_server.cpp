// The network around the hub: the listening socket and the one thread that owns every socket.

#include "cyclops/comms/viewer/foxglove_server.hpp"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <mutex>
#include <thread>

#include "server_hub.hpp"

namespace cyclops::comms::viewer {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

class FoxgloveServer::Impl {
 public:
  explicit Impl(const FoxgloveServerOptions& options)
      : hub(options.name, options.max_queued_bytes_per_client) {}

  Status Listen(const std::string& host, std::uint16_t requested_port) {
    const std::string where = host + ":" + std::to_string(requested_port);
    boost::system::error_code ec;
    tcp::resolver resolver(io);
    const auto endpoints =
        resolver.resolve(host, std::to_string(requested_port),
                         tcp::resolver::passive | tcp::resolver::numeric_service, ec);
    if (ec || endpoints.empty()) {
      return {StatusCode::kInvalidArgument,
              "cannot listen on " + where + ": " + (ec ? ec.message() : "no such address")};
    }
    const tcp::endpoint endpoint = endpoints.begin()->endpoint();
    const auto failed = [&](const char* step) {
      return Status(StatusCode::kUnavailable,
                    "cannot listen on " + where + " (" + step + "): " + ec.message());
    };
    if (acceptor.open(endpoint.protocol(), ec)) {
      return failed("socket");
    }
    // A restarted server takes its port back at once, past the old one's TIME_WAIT sockets.
    if (acceptor.set_option(tcp::acceptor::reuse_address(true), ec)) {
      return failed("SO_REUSEADDR");
    }
    if (acceptor.bind(endpoint, ec)) {
      return failed("bind");
    }
    if (acceptor.listen(asio::socket_base::max_listen_connections, ec)) {
      return failed("listen");
    }
    port = acceptor.local_endpoint(ec).port();
    if (ec) {
      return failed("local address");
    }
    return Status::Ok();
  }

  void Run() {
    AcceptNext();
    thread = std::thread([this] { io.run(); });
  }

  void AcceptNext() {
    acceptor.async_accept([this](boost::system::error_code ec, tcp::socket socket) {
      if (!acceptor.is_open()) {
        return;  // stopped
      }
      if (ec) {
        // Out of descriptors, say: accepting again at once would spin, so wait a moment.
        retry.expires_after(std::chrono::milliseconds(100));
        retry.async_wait([this](boost::system::error_code e) {
          if (!e) {
            AcceptNext();
          }
        });
        return;
      }
      // Small messages (a truck's state) go out at once rather than waiting for an ACK.
      boost::system::error_code ignored;
      socket.set_option(tcp::no_delay(true), ignored);
      if (auto session = hub.Accept(std::move(socket))) {
        session->Start();
      }
      AcceptNext();
    });
  }

  void Stop() {
    std::lock_guard lock(stop_mutex);
    if (!thread.joinable()) {
      return;
    }
    asio::post(io, [this] {
      boost::system::error_code ignored;
      acceptor.close(ignored);
      retry.cancel();
      hub.CloseAll();
    });
    // run() returns once the closed sessions' last handlers have run.
    work.reset();
    thread.join();
  }

  // Declared first, destroyed last: the sessions' sockets belong to it.
  asio::io_context io{1};
  asio::executor_work_guard<asio::io_context::executor_type> work = asio::make_work_guard(io);
  tcp::acceptor acceptor{io};
  asio::steady_timer retry{io};
  foxglove::ServerHub hub;
  std::uint16_t port = 0;
  std::mutex stop_mutex;
  std::thread thread;
};

Result<std::unique_ptr<FoxgloveServer>> FoxgloveServer::Start(
    const FoxgloveServerOptions& options) {
  auto impl = std::make_unique<Impl>(options);
  if (Status status = impl->Listen(options.host, options.port); !status.ok()) {
    return status;
  }
  impl->Run();
  return std::unique_ptr<FoxgloveServer>(new FoxgloveServer(std::move(impl)));
}

FoxgloveServer::FoxgloveServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

FoxgloveServer::~FoxgloveServer() {
  Stop();
}

std::uint16_t FoxgloveServer::port() const {
  return impl_->port;
}

ChannelId FoxgloveServer::AddChannel(const ChannelSpec& channel) {
  return impl_->hub.AddChannel(channel);
}

void FoxgloveServer::Write(ChannelId channel, std::int64_t log_time_ns,
                           std::int64_t /*publish_time_ns*/, std::span<const std::uint8_t> data) {
  impl_->hub.Write(channel, log_time_ns, data);
}

void FoxgloveServer::AddService(const ServiceSpec& spec, ServiceHandler handler) {
  impl_->hub.AddService(spec, std::move(handler));
}

FoxgloveServerStats FoxgloveServer::stats() const {
  return impl_->hub.stats();
}

void FoxgloveServer::Stop() {
  impl_->Stop();
}

}  // namespace cyclops::comms::viewer
