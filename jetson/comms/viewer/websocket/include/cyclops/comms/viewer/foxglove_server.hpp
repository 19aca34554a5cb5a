#pragma once

// A live Foxglove WebSocket server (foxglove.websocket.v1): Foxglove and the dashboard connect
// to it and subscribe to the channels it advertises. It is a ViewerSink, so the centre and the
// live simulator write to it what they would write to an MCAP file.
//
// One thread of its own owns every socket. Write() may be called from any thread and never
// waits on the network: each client has a bounded queue, and a slow client's messages beyond
// it are dropped (and counted), so one viewer on a bad link costs neither memory nor the
// writer's time.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "cyclops/common/status.hpp"
#include "cyclops/comms/viewer/foxglove_protocol.hpp"
#include "cyclops/comms/viewer/viewer_sink.hpp"

namespace cyclops::comms::viewer {

struct FoxgloveServerOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8765;  // 0: any free port (tests)
  std::string name = "cyclops";
  // A slow client's channel messages beyond this are dropped and counted; advertisements and
  // service answers are kept up to twice this, beyond which the client is disconnected.
  std::size_t max_queued_bytes_per_client = 8 << 20;
};

// Returns the response's JSON text, or an error (sent as serviceCallFailure with the message).
using ServiceHandler = std::function<Result<std::string>(std::string_view request_json)>;

struct FoxgloveServerStats {
  std::uint64_t clients_connected = 0;  // open now (upgraded, speaking the protocol)
  std::uint64_t clients_refused =
      0;                            // upgrades refused (no foxglove.websocket.v1, not a WebSocket)
  std::uint64_t subscriptions = 0;  // active now, over all clients
  std::uint64_t messages_sent = 0;  // channel messages written to a client's socket
  std::uint64_t messages_dropped = 0;     // channel messages a full client queue did not take
  std::uint64_t bad_client_messages = 0;  // malformed, unknown or refused client requests
  std::uint64_t service_calls = 0;        // handlers run
};

class FoxgloveServer final : public ViewerSink {
 public:
  // Binds and listens; the error names the address and the reason.
  static Result<std::unique_ptr<FoxgloveServer>> Start(const FoxgloveServerOptions& options);
  ~FoxgloveServer() override;  // Stop()

  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  std::uint16_t port() const;

  // Advertised to the clients connected now and to each new one. Returns 0 once the 65535 ids
  // are spent.
  ChannelId AddChannel(const ChannelSpec& channel) override;
  // Thread-safe, never blocks on the network: a Message Data (its timestamp log_time_ns) to
  // every subscription of the channel. A latched channel keeps its last message and sends it
  // to each new subscriber at once. An unknown channel is ignored.
  void Write(ChannelId channel, std::int64_t log_time_ns, std::int64_t publish_time_ns,
             std::span<const std::uint8_t> data) override;
  // Capability "services": advertised like channels; a call runs the handler on the server's
  // thread. Add services before clients connect: only then does serverInfo name the capability.
  void AddService(const ServiceSpec& spec, ServiceHandler handler);

  FoxgloveServerStats stats() const;
  // Closes every connection and joins the server's thread. Idempotent; not from a handler.
  void Stop();

 private:
  class Impl;
  explicit FoxgloveServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cyclops::comms::viewer
