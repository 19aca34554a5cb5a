#pragma once

// One sink that is several (an MCAP file and a live server at once): each channel is added to
// every sink, each message written to every sink under that sink's own id for the channel.

#include <vector>

#include "cyclops/comms/viewer/viewer_sink.hpp"

namespace cyclops::comms::viewer {

class FanOutSink final : public ViewerSink {
 public:
  explicit FanOutSink(std::vector<ViewerSink*> sinks) : sinks_(std::move(sinks)) {}

  ChannelId AddChannel(const ChannelSpec& channel) override {
    std::vector<ChannelId> ids;
    ids.reserve(sinks_.size());
    for (ViewerSink* sink : sinks_) {
      ids.push_back(sink->AddChannel(channel));
    }
    ids_.push_back(std::move(ids));
    return static_cast<ChannelId>(ids_.size());
  }

  void Write(ChannelId channel, std::int64_t log_time_ns, std::int64_t publish_time_ns,
             std::span<const std::uint8_t> data) override {
    if (channel == 0 || channel > ids_.size()) {
      return;  // not one of ours: each sink would refuse it anyway
    }
    const std::vector<ChannelId>& ids = ids_[channel - 1u];
    for (std::size_t i = 0; i < sinks_.size(); ++i) {
      sinks_[i]->Write(ids[i], log_time_ns, publish_time_ns, data);
    }
  }

 private:
  std::vector<ViewerSink*> sinks_;
  std::vector<std::vector<ChannelId>> ids_;
};

}  // namespace cyclops::comms::viewer
