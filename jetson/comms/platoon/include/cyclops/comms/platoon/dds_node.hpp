#pragma once

// One participant on the platoon network: the three topics of proto/platoon.idl with their QoS,
// a writer and a reader for each. Samples are written with their stamp as the DDS source
// timestamp; readers hand back what has arrived since the last take, never blocking.
//
//   rt/cyclops/truck_state      best effort, keep last 1 per truck (the reader 4: states
//                               between two takes are all taken), 100 ms deadline,
//                               automatic liveliness with a 1 s lease
//   rt/cyclops/platoon_command  reliable, transient local, keep last 1
//   rt/cyclops/platoon_event    reliable, transient local, keep last 32 per truck
//   rt/cyclops/truck_pose       best effort, keep last 1 per truck   } read only by a node
//   rt/cyclops/camera_preview   best effort, keep last 1 per truck   } with read_viewer_topics
//
// A node never hears itself. Who may write which topic is for DDS Security's permissions.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cyclops/comms/platoon/dds_config.hpp"
#include "cyclops/comms/platoon/wire.hpp"

namespace cyclops::comms::platoon {

inline constexpr const char* kStateTopic = "rt/cyclops/truck_state";
inline constexpr const char* kCommandTopic = "rt/cyclops/platoon_command";
inline constexpr const char* kEventTopic = "rt/cyclops/platoon_event";
inline constexpr const char* kPoseTopic = "rt/cyclops/truck_pose";
inline constexpr const char* kPreviewTopic = "rt/cyclops/camera_preview";

template <class T>
struct Received {
  T data{};
  std::int64_t source_ns = 0;  // the writer's stamp
};

struct NodeCounters {
  std::uint64_t states_written = 0;
  std::uint64_t commands_written = 0;
  std::uint64_t events_written = 0;
  std::uint64_t write_errors = 0;
  std::uint64_t states_taken = 0;
  std::uint64_t commands_taken = 0;
  std::uint64_t events_taken = 0;
  std::uint64_t poses_written = 0;
  std::uint64_t previews_written = 0;
  std::uint64_t poses_taken = 0;
  std::uint64_t previews_taken = 0;
  // Trucks whose state missed its deadline, and writers whose liveliness lapsed, since start.
  std::uint64_t state_deadlines_missed = 0;
  std::uint64_t writers_lost = 0;
};

// Whom a node has found on the network.
struct Matched {
  std::uint32_t state_readers = 0;
  std::uint32_t state_writers = 0;
  std::uint32_t command_readers = 0;
  std::uint32_t command_writers = 0;
  std::uint32_t event_readers = 0;
};

class PlatoonNode {
 public:
  static Result<std::unique_ptr<PlatoonNode>> Create(const DdsOptions& options);
  ~PlatoonNode();
  PlatoonNode(const PlatoonNode&) = delete;
  PlatoonNode& operator=(const PlatoonNode&) = delete;

  Status Write(const WireState& state);
  Status Write(const WireCommand& command);
  Status Write(const WireEvent& event);
  Status Write(const WirePose& pose);
  // Refused when larger than kMaxPreviewBytes.
  Status WritePreview(std::uint32_t truck_id, std::int64_t stamp_ns,
                      std::span<const std::uint8_t> jpeg);

  std::vector<Received<WireState>> TakeStates();
  std::vector<Received<WireCommand>> TakeCommands();
  std::vector<Received<WireEvent>> TakeEvents();
  // Empty unless the node reads the viewers' topics (DdsOptions::read_viewer_topics).
  std::vector<Received<WirePose>> TakePoses();
  std::vector<Received<CameraPreview>> TakePreviews();

  // Blocks until a sample has arrived on any topic, or `timeout` passes; true if one has.
  bool WaitForData(Duration timeout);

  Matched matched() const;
  NodeCounters counters() const;
  std::uint32_t domain_id() const { return domain_id_; }

 private:
  PlatoonNode() = default;
  Status Open(const DdsOptions& options, const std::string& config);
  template <class T>
  std::vector<Received<T>> Take(std::int32_t reader, std::uint64_t& taken);
  Status WriteSample(std::int32_t writer, const void* sample, std::int64_t stamp_ns,
                     std::uint64_t& written);

  std::uint32_t domain_id_ = 0;
  std::int32_t domain_ = 0;
  std::int32_t participant_ = 0;
  std::int32_t state_writer_ = 0;
  std::int32_t state_reader_ = 0;
  std::int32_t command_writer_ = 0;
  std::int32_t command_reader_ = 0;
  std::int32_t event_writer_ = 0;
  std::int32_t event_reader_ = 0;
  std::int32_t pose_writer_ = 0;
  std::int32_t pose_reader_ = 0;
  std::int32_t preview_writer_ = 0;
  std::int32_t preview_reader_ = 0;
  std::int32_t waitset_ = 0;
  NodeCounters counters_;
};

}  // namespace cyclops::comms::platoon
