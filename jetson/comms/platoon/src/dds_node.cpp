#include "cyclops/comms/platoon/dds_node.hpp"

#include <dds/dds.h>

#include <array>
#include <map>
#include <mutex>
#include <string>

#include "cyclops/comms/platoon/dds_security.hpp"

namespace cyclops::comms::platoon {
namespace {

constexpr dds_duration_t kStateDeadline = DDS_MSECS(100);
constexpr dds_duration_t kStateLease = DDS_SECS(1);
constexpr dds_duration_t kReliableBlock = DDS_MSECS(100);
constexpr std::int32_t kEventDepth = 32;
// States are taken once per control cycle, at about the rate they are sent: with one sample of
// history, two of a truck's states landing between two takes (the cycles in phase, latency
// jitter) would drop the older in this node's own cache, and the follower's loss monitor
// (v2v_lossy) would count it as lost on the way.
constexpr std::int32_t kStateReaderDepth = 4;
constexpr std::uint32_t kTakeBatch = 16;

Status DdsError(const std::string& what, dds_return_t rc) {
  return {StatusCode::kUnavailable, "dds: " + what + ": " + dds_strretcode(rc)};
}

// Cyclone holds one configuration per domain and process. Nodes in one process (tests, a
// centre with a monitor) share the domain, which is deleted with the last of them.
class DomainRegistry {
 public:
  static DomainRegistry& Instance() {
    static DomainRegistry registry;
    return registry;
  }
  // `identity`: the DDS Security identity certificate of the node (empty: none). Cyclone
  // checks every participant of a domain in one process against the permissions of the first
  // that was secured, so a second identity there would be granted the first one's rights, or
  // refused them: it is refused here, with the reason.
  Result<dds_entity_t> Acquire(std::uint32_t id, const std::string& config,
                               const std::string& identity) {
    const std::lock_guard lock(mutex_);
    auto it = domains_.find(id);
    if (it == domains_.end()) {
      const dds_entity_t domain = dds_create_domain(id, config.c_str());
      if (domain < 0) {
        return DdsError("domain " + std::to_string(id) + " (check the configuration)", domain);
      }
      it = domains_.emplace(id, Entry{domain, 0, identity}).first;
    } else if (it->second.identity != identity) {
      return Status{
          StatusCode::kFailedPrecondition,
          "dds: domain " + std::to_string(id) + ": this process is already on it as '" +
              (it->second.identity.empty() ? "unsecured" : it->second.identity) +
              "'; Cyclone DDS takes one DDS Security identity a domain and process, so '" +
              (identity.empty() ? "unsecured" : identity) + "' needs a process of its own"};
    }
    ++it->second.users;
    return it->second.domain;
  }
  void Release(std::uint32_t id) {
    const std::lock_guard lock(mutex_);
    const auto it = domains_.find(id);
    if (it != domains_.end() && --it->second.users == 0) {
      dds_delete(it->second.domain);
      domains_.erase(it);
    }
  }

 private:
  struct Entry {
    dds_entity_t domain;
    int users;
    std::string identity;
  };
  std::mutex mutex_;
  std::map<std::uint32_t, Entry> domains_;
};

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

Qos StateQos() {
  Qos q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_deadline(q.get(), kStateDeadline);
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, kStateLease);
  dds_qset_destination_order(q.get(), DDS_DESTINATIONORDER_BY_SOURCE_TIMESTAMP);
  dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_PARTICIPANT);
  return q;
}

Qos StateReaderQos() {
  Qos q = StateQos();
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, kStateReaderDepth);
  return q;
}

Qos CommandQos() {
  Qos q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, kReliableBlock);
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_destination_order(q.get(), DDS_DESTINATIONORDER_BY_SOURCE_TIMESTAMP);
  dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_PARTICIPANT);
  return q;
}

// The viewers' topics: the newest of each truck's, nothing kept for a late reader.
Qos ViewerQos() {
  Qos q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_destination_order(q.get(), DDS_DESTINATIONORDER_BY_SOURCE_TIMESTAMP);
  dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_PARTICIPANT);
  return q;
}

Qos EventQos() {
  Qos q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, kReliableBlock);
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, kEventDepth);
  dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_PARTICIPANT);
  return q;
}

}  // namespace

Result<std::unique_ptr<PlatoonNode>> PlatoonNode::Create(const DdsOptions& options) {
  if (Status s = ValidateDomain(options.domain_id); !s.ok()) {
    return s;
  }
  const auto config = ResolveConfig(options);
  if (!config.ok()) {
    return config.status();
  }
  std::unique_ptr<PlatoonNode> node(new PlatoonNode());
  if (Status s = node->Open(options, *config); !s.ok()) {
    return s;
  }
  return node;
}

Status PlatoonNode::Open(const DdsOptions& options, const std::string& config) {
  auto domain = DomainRegistry::Instance().Acquire(
      options.domain_id, config,
      options.security ? options.security->identity_certificate : std::string());
  if (!domain.ok()) {
    return domain.status();
  }
  domain_id_ = options.domain_id;
  domain_ = *domain;
  Qos participant_qos(dds_create_qos());
  if (options.security) {
    for (const auto& [name, value] : SecurityProperties(*options.security)) {
      dds_qset_prop(participant_qos.get(), name.c_str(), value.c_str());
    }
  }
  participant_ = dds_create_participant(options.domain_id, participant_qos.get(), nullptr);
  if (participant_ < 0) {
    return DdsError(options.security ? "participant (DDS Security refused " +
                                           options.security->identity_certificate +
                                           " or its permissions; Cyclone's log says why)"
                                     : std::string("participant"),
                    participant_);
  }
  struct Endpoint {
    const dds_topic_descriptor_t* type;
    const char* topic;
    Qos qos;
    Qos reader_qos;
    dds_entity_t* writer;
    dds_entity_t* reader;
    bool written;  // by this member's role
    bool read = true;
  };
  const bool trucks_write = options.role != MemberRole::kCenter;
  const bool center_writes = options.role != MemberRole::kTruck;
  std::array<Endpoint, 5> endpoints = {
      Endpoint{&cyclops_msg_dds__TruckState__desc, kStateTopic, StateQos(), StateReaderQos(),
               &state_writer_, &state_reader_, trucks_write},
      Endpoint{&cyclops_msg_dds__PlatoonCommand__desc, kCommandTopic, CommandQos(), CommandQos(),
               &command_writer_, &command_reader_, center_writes},
      Endpoint{&cyclops_msg_dds__PlatoonEvent__desc, kEventTopic, EventQos(), EventQos(),
               &event_writer_, &event_reader_, trucks_write},
      Endpoint{&cyclops_msg_dds__TruckPose__desc, kPoseTopic, ViewerQos(), ViewerQos(),
               &pose_writer_, &pose_reader_, trucks_write, options.read_viewer_topics},
      Endpoint{&cyclops_msg_dds__CameraPreview__desc, kPreviewTopic, ViewerQos(), ViewerQos(),
               &preview_writer_, &preview_reader_, trucks_write, options.read_viewer_topics}};
  for (Endpoint& e : endpoints) {
    const dds_entity_t topic =
        dds_create_topic(participant_, e.type, e.topic, e.qos.get(), nullptr);
    if (topic < 0) {
      return DdsError(std::string("topic ") + e.topic, topic);
    }
    if (e.written) {
      *e.writer = dds_create_writer(participant_, topic, e.qos.get(), nullptr);
      if (*e.writer < 0) {
        return DdsError(std::string("writer on ") + e.topic, *e.writer);
      }
    }
    if (!e.read) {
      continue;
    }
    *e.reader = dds_create_reader(participant_, topic, e.reader_qos.get(), nullptr);
    if (*e.reader < 0) {
      return DdsError(std::string("reader on ") + e.topic, *e.reader);
    }
  }
  waitset_ = dds_create_waitset(participant_);
  if (waitset_ < 0) {
    return DdsError("waitset", waitset_);
  }
  for (const dds_entity_t reader :
       {state_reader_, command_reader_, event_reader_, pose_reader_, preview_reader_}) {
    if (reader <= 0) {
      continue;  // a topic this node does not read
    }
    const dds_entity_t condition = dds_create_readcondition(reader, DDS_ANY_STATE);
    if (condition < 0) {
      return DdsError("read condition", condition);
    }
    if (const dds_return_t rc = dds_waitset_attach(waitset_, condition, reader); rc < 0) {
      return DdsError("waitset", rc);
    }
  }
  return Status::Ok();
}

PlatoonNode::~PlatoonNode() {
  if (participant_ > 0) {
    dds_delete(participant_);
  }
  if (domain_ > 0) {
    DomainRegistry::Instance().Release(domain_id_);
  }
}

Status PlatoonNode::WriteSample(std::int32_t writer, const void* sample, std::int64_t stamp_ns,
                                std::uint64_t& written) {
  if (writer <= 0) {
    ++counters_.write_errors;
    return {StatusCode::kPermissionDenied, "dds: write: not this member's topic to write"};
  }
  const dds_return_t rc = dds_write_ts(writer, sample, stamp_ns);
  if (rc != DDS_RETCODE_OK) {
    ++counters_.write_errors;
    return DdsError("write", rc);
  }
  ++written;
  return Status::Ok();
}

Status PlatoonNode::Write(const WireState& state) {
  return WriteSample(state_writer_, &state, state.stamp_ns, counters_.states_written);
}

Status PlatoonNode::Write(const WireCommand& command) {
  return WriteSample(command_writer_, &command, command.stamp_ns, counters_.commands_written);
}

Status PlatoonNode::Write(const WireEvent& event) {
  return WriteSample(event_writer_, &event, event.stamp_ns, counters_.events_written);
}

Status PlatoonNode::Write(const WirePose& pose) {
  return WriteSample(pose_writer_, &pose, pose.stamp_ns, counters_.poses_written);
}

Status PlatoonNode::WritePreview(std::uint32_t truck_id, std::int64_t stamp_ns,
                                 std::span<const std::uint8_t> jpeg) {
  if (jpeg.size() > kMaxPreviewBytes) {
    ++counters_.write_errors;
    return {StatusCode::kInvalidArgument, "dds: camera preview of " + std::to_string(jpeg.size()) +
                                              " bytes: at most " +
                                              std::to_string(kMaxPreviewBytes)};
  }
  cyclops_msg_dds__CameraPreview_ sample{};
  sample.truck_id = truck_id;
  sample.stamp_ns = stamp_ns;
  sample.jpeg._length = static_cast<std::uint32_t>(jpeg.size());
  sample.jpeg._maximum = sample.jpeg._length;
  // Cyclone only reads the buffer while writing; it is never released through the sample.
  sample.jpeg._buffer = const_cast<std::uint8_t*>(jpeg.data());
  sample.jpeg._release = false;
  return WriteSample(preview_writer_, &sample, stamp_ns, counters_.previews_written);
}

template <class T>
std::vector<Received<T>> PlatoonNode::Take(std::int32_t reader, std::uint64_t& taken) {
  std::vector<Received<T>> out;
  std::array<void*, kTakeBatch> samples{};
  std::array<dds_sample_info_t, kTakeBatch> infos{};
  for (;;) {
    samples.fill(nullptr);  // null: Cyclone lends its own buffers
    const dds_return_t n = dds_take(reader, samples.data(), infos.data(), kTakeBatch, kTakeBatch);
    if (n <= 0) {
      break;
    }
    for (dds_return_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (infos[k].valid_data) {  // the rest are instance state changes (a writer gone)
        out.push_back({*static_cast<const T*>(samples[k]), infos[k].source_timestamp});
        ++taken;
      }
    }
    dds_return_loan(reader, samples.data(), n);
    if (static_cast<std::uint32_t>(n) < kTakeBatch) {
      break;
    }
  }
  return out;
}

std::vector<Received<WireState>> PlatoonNode::TakeStates() {
  dds_requested_deadline_missed_status_t deadline{};
  if (dds_get_requested_deadline_missed_status(state_reader_, &deadline) == DDS_RETCODE_OK &&
      deadline.total_count_change > 0) {
    counters_.state_deadlines_missed += static_cast<std::uint64_t>(deadline.total_count_change);
  }
  dds_liveliness_changed_status_t liveliness{};
  if (dds_get_liveliness_changed_status(state_reader_, &liveliness) == DDS_RETCODE_OK &&
      liveliness.not_alive_count_change > 0) {
    counters_.writers_lost += static_cast<std::uint64_t>(liveliness.not_alive_count_change);
  }
  return Take<WireState>(state_reader_, counters_.states_taken);
}

std::vector<Received<WireCommand>> PlatoonNode::TakeCommands() {
  return Take<WireCommand>(command_reader_, counters_.commands_taken);
}

std::vector<Received<WireEvent>> PlatoonNode::TakeEvents() {
  return Take<WireEvent>(event_reader_, counters_.events_taken);
}

std::vector<Received<WirePose>> PlatoonNode::TakePoses() {
  if (pose_reader_ <= 0) {
    return {};
  }
  return Take<WirePose>(pose_reader_, counters_.poses_taken);
}

std::vector<Received<CameraPreview>> PlatoonNode::TakePreviews() {
  std::vector<Received<CameraPreview>> out;
  if (preview_reader_ <= 0) {
    return out;
  }
  // The sequence's bytes are the middleware's: copied out before the loan goes back.
  std::array<void*, kTakeBatch> samples{};
  std::array<dds_sample_info_t, kTakeBatch> infos{};
  for (;;) {
    samples.fill(nullptr);
    const dds_return_t n =
        dds_take(preview_reader_, samples.data(), infos.data(), kTakeBatch, kTakeBatch);
    if (n <= 0) {
      break;
    }
    for (dds_return_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (!infos[k].valid_data) {
        continue;
      }
      const auto* p = static_cast<const cyclops_msg_dds__CameraPreview_*>(samples[k]);
      CameraPreview preview;
      preview.truck_id = p->truck_id;
      preview.stamp_ns = p->stamp_ns;
      preview.jpeg.assign(p->jpeg._buffer, p->jpeg._buffer + p->jpeg._length);
      out.push_back({std::move(preview), infos[k].source_timestamp});
      ++counters_.previews_taken;
    }
    dds_return_loan(preview_reader_, samples.data(), n);
    if (static_cast<std::uint32_t>(n) < kTakeBatch) {
      break;
    }
  }
  return out;
}

bool PlatoonNode::WaitForData(Duration timeout) {
  return dds_waitset_wait(waitset_, nullptr, 0, timeout.count()) > 0;
}

Matched PlatoonNode::matched() const {
  Matched m;
  dds_publication_matched_status_t pub{};
  dds_subscription_matched_status_t sub{};
  if (dds_get_publication_matched_status(state_writer_, &pub) == DDS_RETCODE_OK) {
    m.state_readers = pub.current_count;
  }
  if (dds_get_subscription_matched_status(state_reader_, &sub) == DDS_RETCODE_OK) {
    m.state_writers = sub.current_count;
  }
  if (dds_get_publication_matched_status(command_writer_, &pub) == DDS_RETCODE_OK) {
    m.command_readers = pub.current_count;
  }
  if (dds_get_subscription_matched_status(command_reader_, &sub) == DDS_RETCODE_OK) {
    m.command_writers = sub.current_count;
  }
  if (dds_get_publication_matched_status(event_writer_, &pub) == DDS_RETCODE_OK) {
    m.event_readers = pub.current_count;
  }
  return m;
}

NodeCounters PlatoonNode::counters() const {
  return counters_;
}

}  // namespace cyclops::comms::platoon
