#pragma once

// Where the field's viewers (Foxglove, or anything that reads MCAP or speaks
// foxglove.websocket.v1) get Cyclops's data: a set of channels, each a topic with its message
// encoding and schema, and messages on them stamped with their log time. An MCAP file
// (mcap_writer.hpp) and a live Foxglove WebSocket server (foxglove_server.hpp) are both sinks,
// so that a run's file and a live platoon carry the same channels with the same schemas.

#include <cstdint>
#include <span>
#include <string>

namespace cyclops::comms::viewer {

struct ChannelSpec {
  std::string topic;  // e.g. "/lv/state"
  std::string message_encoding = "json";
  std::string schema_name;  // e.g. "foxglove.FrameTransform"
  std::string schema_encoding = "jsonschema";
  std::string schema;  // the schema's text
  // A viewer that joins late gets the channel's last message at once (the track's lines,
  // written once): the live server resends it to each new subscriber.
  bool latched = false;
};

using ChannelId = std::uint16_t;

class ViewerSink {
 public:
  virtual ~ViewerSink() = default;
  // Channels are added before or between messages; ids are the sink's own, from 1.
  virtual ChannelId AddChannel(const ChannelSpec& channel) = 0;
  // `log_time_ns`: when the data was true (the run's time in a simulation, the wall clock on
  // a platoon); `publish_time_ns` when it was sent, where that differs.
  virtual void Write(ChannelId channel, std::int64_t log_time_ns, std::int64_t publish_time_ns,
                     std::span<const std::uint8_t> data) = 0;
};

}  // namespace cyclops::comms::viewer
