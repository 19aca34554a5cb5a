#pragma once

// The server's protocol state: channels, services, clients and their subscriptions, and what
// each client message does to them. The network (acceptor, thread) is foxglove_server.cpp's;
// the sessions call in here on the io_context thread, Write() and the Add*() from any thread.

#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "client_session.hpp"
#include "cyclops/comms/viewer/foxglove_server.hpp"

namespace cyclops::comms::viewer::foxglove {

class ServerHub final : public SessionHost {
 public:
  ServerHub(std::string name, std::size_t max_queued_bytes_per_client);

  ChannelId AddChannel(const ChannelSpec& spec);
  void Write(ChannelId channel, std::int64_t log_time_ns, std::span<const std::uint8_t> data);
  void AddService(const ServiceSpec& spec, ServiceHandler handler);
  FoxgloveServerStats stats() const;

  // io_context thread: a new connection's session, or none once stopped.
  std::shared_ptr<ClientSession> Accept(boost::asio::ip::tcp::socket socket);
  // io_context thread: refuses new work and closes every session.
  void CloseAll();

  void OnOpen(const std::shared_ptr<ClientSession>& session) override;
  void OnRefused() override;
  void OnText(const std::shared_ptr<ClientSession>& session, std::string_view text) override;
  void OnBinary(const std::shared_ptr<ClientSession>& session,
                std::span<const std::uint8_t> bytes) override;
  void OnSent(const OutFrame& frame) override;
  void OnClosed(const std::shared_ptr<ClientSession>& session) override;

 private:
  using Body = std::shared_ptr<const std::vector<std::uint8_t>>;
  struct Subscriber {
    std::shared_ptr<ClientSession> session;
    std::uint32_t subscription_id = 0;
  };
  struct Channel {
    ChannelSpec spec;
    std::vector<Subscriber> subscribers;
    Body last;  // latched channels only
    std::uint64_t last_time_ns = 0;
  };
  struct Service {
    ServiceSpec spec;
    std::shared_ptr<const ServiceHandler> handler;
  };
  struct Client {
    std::shared_ptr<ClientSession> session;
    bool open = false;
    std::map<std::uint32_t, ChannelId> subscriptions;  // subscription id -> channel
  };

  void Deliver(ClientSession& session, std::uint32_t subscription_id, std::uint64_t time_ns,
               Body body);
  // Counts a bad request and tells the client why it was ignored.
  void Reject(ClientSession& session, const std::string& why);
  void HandleSubscribe(const std::shared_ptr<ClientSession>& session, const Subscribe& message);
  void HandleUnsubscribe(const std::shared_ptr<ClientSession>& session, const Unsubscribe& message);
  void HandleServiceCall(const std::shared_ptr<ClientSession>& session,
                         const ServiceCallRequest& request);

  const std::string name_;
  const std::string session_id_;
  const std::size_t max_queued_bytes_;

  mutable std::mutex mutex_;
  bool stopped_ = false;
  std::map<ChannelId, Channel> channels_;
  ChannelId next_channel_ = 1;
  std::map<std::uint32_t, Service> services_;
  std::uint32_t next_service_ = 1;
  std::map<const ClientSession*, Client> clients_;

  std::atomic<std::uint64_t> refused_{0};
  std::atomic<std::uint64_t> sent_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> bad_{0};
  std::atomic<std::uint64_t> service_calls_{0};
};

}  // namespace cyclops::comms::viewer::foxglove
