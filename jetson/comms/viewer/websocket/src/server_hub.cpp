#include "server_hub.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <limits>
#include <type_traits>
#include <utility>
#include <variant>

namespace cyclops::comms::viewer::foxglove {
namespace {

std::string NewSessionId() {
  // A viewer that reconnects to a restarted server sees a new session and drops what it had.
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return std::to_string(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count());
}

}  // namespace

ServerHub::ServerHub(std::string name, std::size_t max_queued_bytes_per_client)
    : name_(std::move(name)),
      session_id_(NewSessionId()),
      max_queued_bytes_(max_queued_bytes_per_client) {}

ChannelId ServerHub::AddChannel(const ChannelSpec& spec) {
  std::lock_guard lock(mutex_);
  if (next_channel_ == 0) {
    return 0;  // wrapped: all ids are spent
  }
  const ChannelId id = next_channel_++;
  channels_[id].spec = spec;
  const AdvertisedChannel advertised{id, spec};
  const std::string text = EncodeAdvertise(std::span(&advertised, 1));
  for (auto& [key, client] : clients_) {
    if (client.open) {
      client.session->Send(TextFrame(text));
    }
  }
  return id;
}

void ServerHub::AddService(const ServiceSpec& spec, ServiceHandler handler) {
  std::lock_guard lock(mutex_);
  const std::uint32_t id = next_service_++;
  services_[id] = {spec, std::make_shared<const ServiceHandler>(std::move(handler))};
  const AdvertisedService advertised{id, spec};
  const std::string text = EncodeAdvertiseServices(std::span(&advertised, 1));
  for (auto& [key, client] : clients_) {
    if (client.open) {
      client.session->Send(TextFrame(text));
    }
  }
}

void ServerHub::Write(ChannelId channel_id, std::int64_t log_time_ns,
                      std::span<const std::uint8_t> data) {
  const auto time_ns = static_cast<std::uint64_t>(std::max<std::int64_t>(log_time_ns, 0));
  std::lock_guard lock(mutex_);
  const auto found = channels_.find(channel_id);
  if (stopped_ || found == channels_.end()) {
    return;
  }
  Channel& channel = found->second;
  if (channel.subscribers.empty() && !channel.spec.latched) {
    return;
  }
  // One copy of the payload, shared by every subscriber's queue.
  auto body = std::make_shared<const std::vector<std::uint8_t>>(data.begin(), data.end());
  if (channel.spec.latched) {
    channel.last = body;
    channel.last_time_ns = time_ns;
  }
  for (const Subscriber& subscriber : channel.subscribers) {
    Deliver(*subscriber.session, subscriber.subscription_id, time_ns, body);
  }
}

void ServerHub::Deliver(ClientSession& session, std::uint32_t subscription_id,
                        std::uint64_t time_ns, Body body) {
  OutFrame frame;
  frame.binary = true;
  frame.droppable = true;
  frame.header = EncodeMessageDataHeader(subscription_id, time_ns);
  frame.header_bytes = kMessageDataHeaderBytes;
  frame.body = std::move(body);
  if (session.Send(std::move(frame)) == SendResult::kDropped) {
    ++dropped_;
  }
}

FoxgloveServerStats ServerHub::stats() const {
  FoxgloveServerStats stats;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [key, client] : clients_) {
      stats.clients_connected += client.open ? 1 : 0;
      stats.subscriptions += client.subscriptions.size();
    }
  }
  stats.clients_refused = refused_;
  stats.messages_sent = sent_;
  stats.messages_dropped = dropped_;
  stats.bad_client_messages = bad_;
  stats.service_calls = service_calls_;
  return stats;
}

std::shared_ptr<ClientSession> ServerHub::Accept(boost::asio::ip::tcp::socket socket) {
  std::lock_guard lock(mutex_);
  if (stopped_) {
    return nullptr;
  }
  auto session = std::make_shared<ClientSession>(std::move(socket), *this, max_queued_bytes_);
  clients_[session.get()].session = session;
  return session;
}

void ServerHub::CloseAll() {
  std::vector<std::shared_ptr<ClientSession>> sessions;
  {
    std::lock_guard lock(mutex_);
    stopped_ = true;
    for (const auto& [key, client] : clients_) {
      sessions.push_back(client.session);
    }
  }
  for (const auto& session : sessions) {
    session->Close();
  }
}

void ServerHub::OnOpen(const std::shared_ptr<ClientSession>& session) {
  std::lock_guard lock(mutex_);
  const auto found = clients_.find(session.get());
  if (found == clients_.end()) {
    return;
  }
  found->second.open = true;
  ServerInfo info{name_, {}, session_id_};
  if (!services_.empty()) {
    info.capabilities.push_back("services");
  }
  session->Send(TextFrame(EncodeServerInfo(info)));
  if (!channels_.empty()) {
    std::vector<AdvertisedChannel> channels;
    for (const auto& [id, channel] : channels_) {
      channels.push_back({id, channel.spec});
    }
    session->Send(TextFrame(EncodeAdvertise(channels)));
  }
  if (!services_.empty()) {
    std::vector<AdvertisedService> services;
    for (const auto& [id, service] : services_) {
      services.push_back({id, service.spec});
    }
    session->Send(TextFrame(EncodeAdvertiseServices(services)));
  }
}

void ServerHub::OnRefused() {
  ++refused_;
}

void ServerHub::OnSent(const OutFrame& frame) {
  if (frame.droppable) {
    ++sent_;
  }
}

void ServerHub::OnClosed(const std::shared_ptr<ClientSession>& session) {
  std::lock_guard lock(mutex_);
  const auto found = clients_.find(session.get());
  if (found == clients_.end()) {
    return;
  }
  for (const auto& [subscription_id, channel_id] : found->second.subscriptions) {
    auto& subscribers = channels_[channel_id].subscribers;
    std::erase_if(subscribers, [&](const Subscriber& s) { return s.session == session; });
  }
  clients_.erase(found);
}

void ServerHub::Reject(ClientSession& session, const std::string& why) {
  ++bad_;
  session.Send(TextFrame(EncodeStatus(StatusLevel::kError, why)));
}

void ServerHub::OnText(const std::shared_ptr<ClientSession>& session, std::string_view text) {
  Result<ClientMessage> message = DecodeClientText(text);
  if (!message.ok()) {
    Reject(*session, message.status().message() + "; ignored");
    return;
  }
  if (const auto* subscribe = std::get_if<Subscribe>(&*message)) {
    HandleSubscribe(session, *subscribe);
  } else if (const auto* unsubscribe = std::get_if<Unsubscribe>(&*message)) {
    HandleUnsubscribe(session, *unsubscribe);
  } else {
    Reject(*session, "a service call must be a binary message; ignored");
  }
}

void ServerHub::OnBinary(const std::shared_ptr<ClientSession>& session,
                         std::span<const std::uint8_t> bytes) {
  Result<ClientMessage> message = DecodeClientBinary(bytes);
  if (!message.ok()) {
    Reject(*session, message.status().message() + "; ignored");
    return;
  }
  if (const auto* call = std::get_if<ServiceCallRequest>(&*message)) {
    HandleServiceCall(session, *call);
  }
}

void ServerHub::HandleSubscribe(const std::shared_ptr<ClientSession>& session,
                                const Subscribe& message) {
  std::lock_guard lock(mutex_);
  const auto found_client = clients_.find(session.get());
  if (found_client == clients_.end()) {
    return;
  }
  Client& client = found_client->second;
  for (const Subscription& subscription : message.subscriptions) {
    const auto channel = subscription.channel_id <= std::numeric_limits<ChannelId>::max()
                             ? channels_.find(static_cast<ChannelId>(subscription.channel_id))
                             : channels_.end();
    if (client.subscriptions.contains(subscription.id)) {
      Reject(*session, "subscription id " + std::to_string(subscription.id) +
                           " is already in use; subscription ignored");
      continue;
    }
    if (channel == channels_.end()) {
      Reject(*session, "channel " + std::to_string(subscription.channel_id) +
                           " is not advertised; subscription ignored");
      continue;
    }
    client.subscriptions[subscription.id] = channel->first;
    channel->second.subscribers.push_back({session, subscription.id});
    if (channel->second.last) {
      Deliver(*session, subscription.id, channel->second.last_time_ns, channel->second.last);
    }
  }
}

void ServerHub::HandleUnsubscribe(const std::shared_ptr<ClientSession>& session,
                                  const Unsubscribe& message) {
  std::lock_guard lock(mutex_);
  const auto found_client = clients_.find(session.get());
  if (found_client == clients_.end()) {
    return;
  }
  Client& client = found_client->second;
  for (const std::uint32_t id : message.subscription_ids) {
    const auto found = client.subscriptions.find(id);
    if (found == client.subscriptions.end()) {
      Reject(*session, "subscription id " + std::to_string(id) +
                           " is not subscribed; unsubscription ignored");
      continue;
    }
    std::erase_if(channels_[found->second].subscribers, [&](const Subscriber& s) {
      return s.session == session && s.subscription_id == id;
    });
    client.subscriptions.erase(found);
  }
}

void ServerHub::HandleServiceCall(const std::shared_ptr<ClientSession>& session,
                                  const ServiceCallRequest& request) {
  std::shared_ptr<const ServiceHandler> handler;
  {
    std::lock_guard lock(mutex_);
    const auto found = services_.find(request.service_id);
    if (found != services_.end()) {
      handler = found->second.handler;
    }
  }
  const auto fail = [&](const std::string& why) {
    session->Send(TextFrame(EncodeServiceCallFailure(request.service_id, request.call_id, why)));
  };
  if (!handler) {
    ++bad_;
    fail("no service has id " + std::to_string(request.service_id));
    return;
  }
  if (request.encoding != "json") {
    ++bad_;
    fail("this server's services take JSON, not \"" + request.encoding + "\"");
    return;
  }
  ++service_calls_;
  // The handler runs without the lock, so that it may write to channels itself.
  Result<std::string> response = Status(StatusCode::kInternal, "the service gave no answer");
  try {
    response = (*handler)(request.data);
  } catch (const std::exception& e) {
    response = Status(StatusCode::kInternal, std::string("the service failed: ") + e.what());
  }
  if (!response.ok()) {
    fail(response.status().message());
    return;
  }
  const std::string& json = *response;
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(json.data());
  session->Send(BinaryFrame(EncodeServiceCallResponse(request.service_id, request.call_id, "json",
                                                      std::span(bytes, json.size()))));
}

}  // namespace cyclops::comms::viewer::foxglove
