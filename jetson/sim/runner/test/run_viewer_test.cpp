// A run shown to a viewer: every channel a viewer needs, at its rate, each message JSON stamped
// with the run's time, the same messages in the same order for the same seed (the JPEGs are
// encoded off the run's thread), and a crashed truck shown in no mode.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cyclops/sim/runner.hpp"
#include "cyclops/sim/sim_truck.hpp"

namespace cyclops::sim {
namespace {

using comms::viewer::ChannelId;
using comms::viewer::ChannelSpec;

class RecordingSink final : public comms::viewer::ViewerSink {
 public:
  ChannelId AddChannel(const ChannelSpec& channel) override {
    channels.push_back(channel);
    return static_cast<ChannelId>(channels.size());
  }
  void Write(ChannelId channel, std::int64_t log_time_ns, std::int64_t /*publish_time_ns*/,
             std::span<const std::uint8_t> data) override {
    messages.push_back({channel, log_time_ns, std::string(data.begin(), data.end())});
  }
  std::size_t Count(const std::string& topic) const {
    std::size_t n = 0;
    for (const Message& m : messages) {
      n += channels[static_cast<std::size_t>(m.channel) - 1].topic == topic ? 1u : 0u;
    }
    return n;
  }
  std::vector<nlohmann::json> On(const std::string& topic) const {
    std::vector<nlohmann::json> out;
    for (const Message& m : messages) {
      if (channels[static_cast<std::size_t>(m.channel) - 1].topic == topic) {
        out.push_back(nlohmann::json::parse(m.bytes));
      }
    }
    return out;
  }

  struct Message {
    ChannelId channel;
    std::int64_t log_time_ns;
    std::string bytes;
    bool operator==(const Message&) const = default;
  };
  std::vector<ChannelSpec> channels;
  std::vector<Message> messages;
};

Scenario Short(const std::string& extra, double duration_s = 4.0) {
  const std::string text = R"(
name: viewer
seed: 3
duration_s: )" + std::to_string(duration_s) +
                           R"(
track: k_track_oval.yaml
start_s_m: 7.0
trucks: [{name: LV, id: 0}, {name: FV1, id: 1}, {name: FV2, id: 2}]
center:
  schedule:
    - {t_s: 0, speed_mps: 0.8, gap_m: 1.2}
)" + extra;
  Result<Scenario> s =
      Scenario::Parse(text, "viewer.yaml", std::string(CYCLOPS_SOURCE_DIR) + "/config/tracks");
  EXPECT_TRUE(s.ok()) << s.status().message();
  return *s;
}

RecordingSink Shown(const Scenario& scenario, ViewerOptions options = {}) {
  RecordingSink sink;
  RunOptions run;
  run.viewer = &sink;
  run.viewer_options = options;
  const Result<RunRecord> record = RunScenario(scenario, run);
  EXPECT_TRUE(record.ok()) << record.status().message();
  return sink;
}

TEST(RunViewer, ShowsEveryChannelAtItsRate) {
  const RecordingSink sink = Shown(Short(""));
  std::map<std::string, std::string> schemas;
  for (const ChannelSpec& c : sink.channels) {
    schemas[c.topic] = c.schema_name;
    EXPECT_EQ(c.message_encoding, "json") << c.topic;
  }
  EXPECT_EQ(schemas["/track"], "foxglove.SceneUpdate");
  EXPECT_EQ(schemas["/trucks"], "foxglove.SceneUpdate");
  EXPECT_EQ(schemas["/tf"], "foxglove.FrameTransform");
  EXPECT_EQ(schemas["/fv1/state"], "cyclops.TruckState");
  EXPECT_EQ(schemas["/fv2/lidar"], "foxglove.LaserScan");
  EXPECT_EQ(schemas["/events"], "cyclops.PlatoonEvent");
  EXPECT_EQ(schemas.count("/lv/camera"), 0u);  // this run renders no frames

  EXPECT_EQ(sink.Count("/track"), 1u);
  EXPECT_EQ(sink.Count("/trucks"), 80u);      // 20 Hz for 4 s
  EXPECT_EQ(sink.Count("/tf"), 2u * 3 * 80);  // each tractor and trailer
  EXPECT_NEAR(static_cast<double>(sink.Count("/lv/state")), 4 * 30, 2);
  const double lidar_hz = TruckSpec::ForTruck(1, "FV1").lidar.rate_hz;
  EXPECT_NEAR(static_cast<double>(sink.Count("/fv1/lidar")), 4 * lidar_hz, 2);
  EXPECT_EQ(sink.Count("/center/command"), 40u);  // every 0.1 s
  // Each truck's first state says where it starts.
  EXPECT_GE(sink.Count("/events"), 3u);

  const std::vector<nlohmann::json> states = sink.On("/fv1/state");
  EXPECT_EQ(states.front()["truck"], "FV1");
  EXPECT_LT(states.back()["timestamp"]["sec"].get<int>(), 4);
  EXPECT_TRUE(states.back()["lane_offset_m"].is_number());
  const nlohmann::json scene = sink.On("/trucks").back();
  ASSERT_EQ(scene["entities"].size(), 3u);
  EXPECT_EQ(scene["entities"][1]["id"], "FV1");
  EXPECT_EQ(scene["entities"][1]["cubes"].size(), 2u);
  EXPECT_FALSE(sink.On("/track").front()["entities"][0]["lines"].empty());
}

TEST(RunViewer, TheSameSeedShowsTheSameMessagesInTheSameOrder) {
  const std::string camera = "camera: {render: true}\nperception: {mode: sensors}\n";
  ViewerOptions options;
  options.camera_hz = 5.0;
  // Short: rendering and perceiving are slow in a debug build, and slower under emulation.
  const RecordingSink a = Shown(Short(camera, 2.0), options);
  const RecordingSink b = Shown(Short(camera, 2.0), options);
  ASSERT_EQ(a.messages.size(), b.messages.size());
  EXPECT_TRUE(a.messages == b.messages);
  EXPECT_NEAR(static_cast<double>(a.Count("/fv2/camera")), 2 * 5, 1);
  EXPECT_NEAR(static_cast<double>(a.Count("/fv2/camera/lane")), 2 * 5, 1);
  const nlohmann::json image = a.On("/lv/camera/lane").back();
  EXPECT_EQ(image["format"], "jpeg");
  EXPECT_EQ(image["data"].get<std::string>().substr(0, 4), "/9j/");  // a JPEG's FF D8 FF
}

TEST(RunViewer, ACrashedTrucksBoxIsShownInNoMode) {
  const RecordingSink sink = Shown(Short(R"(
faults:
  - {kind: jetson_crash, truck: FV1, t_s: 1.0}
)"));
  const nlohmann::json scene = sink.On("/trucks").back();
  EXPECT_EQ(scene["entities"][1]["metadata"][1]["value"], "UNKNOWN");
  EXPECT_EQ(scene["entities"][0]["metadata"][1]["value"], "NORMAL");
}

}  // namespace
}  // namespace cyclops::sim
