// Every encoder's message against its own channel's schema (each required field present with
// its type, recursively), and the values that carry meaning: unknown as null, yaw as a
// quaternion, bytes as base64, faults by name.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "cyclops/comms/viewer/foxglove_messages.hpp"
#include "cyclops/comms/viewer/platoon_channels.hpp"

namespace cyclops::comms::viewer {
namespace {

using nlohmann::json;

bool HasType(const json& value, const std::string& type) {
  if (type == "number") {
    return value.is_number();
  }
  if (type == "integer") {
    return value.is_number_integer();
  }
  if (type == "string") {
    return value.is_string();
  }
  if (type == "boolean") {
    return value.is_boolean();
  }
  if (type == "array") {
    return value.is_array();
  }
  if (type == "object") {
    return value.is_object();
  }
  return type == "null" && value.is_null();
}

// A small JSON Schema check: types (one or a list), required properties, array items.
void ExpectMatches(const json& value, const json& schema, const std::string& path) {
  if (schema.contains("type")) {
    const json& t = schema["type"];
    bool ok = false;
    for (const json& one : t.is_array() ? t : json::array({t})) {
      ok = ok || HasType(value, one.get<std::string>());
    }
    ASSERT_TRUE(ok) << path << ": " << value.dump() << " is not " << t.dump();
  }
  if (value.is_object() && schema.contains("properties")) {
    for (const json& name : schema.value("required", json::array())) {
      ASSERT_TRUE(value.contains(name.get<std::string>())) << path << "." << name;
    }
    for (const auto& [name, sub] : schema["properties"].items()) {
      if (value.contains(name)) {
        ExpectMatches(value[name], sub, path + "." + name);
      }
    }
    for (const auto& [name, unused] : value.items()) {
      EXPECT_TRUE(schema["properties"].contains(name)) << path << "." << name << " not in schema";
    }
  }
  if (value.is_array() && schema.contains("items")) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      ExpectMatches(value[i], schema["items"], path + "[" + std::to_string(i) + "]");
    }
  }
}

json Check(const ChannelSpec& channel, const std::string& message) {
  EXPECT_EQ(channel.message_encoding, "json");
  EXPECT_EQ(channel.schema_encoding, "jsonschema");
  const json schema = json::parse(channel.schema);
  EXPECT_EQ(schema["title"], channel.schema_name);
  const json value = json::parse(message);
  ExpectMatches(value, schema, channel.topic);
  return value;
}

TEST(ViewerChannels, TruckStateSaysWhatIsMeasuredAndWhatIsUnknown) {
  PlatoonState s;
  s.truck_id = 1;
  s.sequence = 7;
  s.mode = Mode::kDegraded;
  s.faults = kFaultCameraUnhealthy | kFaultLaneLost;
  s.cause = kFaultCameraUnhealthy;
  s.speed_mps = 0.8;
  s.gap_m = 1.1;
  s.gap_reference_m = 1.2;
  s.lane_offset_m = -0.012;
  // lane_keeping_error_m unknown: trailer-following
  const json v = Check(TruckStateChannel("/fv1/state"), EncodeTruckState(s, "FV1", 1'500'000'000));
  EXPECT_EQ(v["timestamp"]["sec"], 1);
  EXPECT_EQ(v["timestamp"]["nsec"], 500'000'000);
  EXPECT_EQ(v["mode"], "DEGRADED");
  EXPECT_EQ(v["faults"], json::array({"lane_lost", "camera_unhealthy"}));
  EXPECT_EQ(v["cause"], json::array({"camera_unhealthy"}));
  EXPECT_DOUBLE_EQ(v["lane_offset_m"].get<double>(), -0.012);
  EXPECT_TRUE(v["lane_keeping_error_m"].is_null());
  EXPECT_DOUBLE_EQ(v["gap_m"].get<double>(), 1.1);

  PlatoonState leader;  // a leader has no gap
  const json l = Check(TruckStateChannel("/lv/state"), EncodeTruckState(leader, "LV", 0));
  EXPECT_TRUE(l["gap_m"].is_null());
  EXPECT_TRUE(l["lane_offset_m"].is_null());
  EXPECT_EQ(l["faults"], json::array());
}

TEST(ViewerChannels, TheSchemaNamesEachLateralQuantityApart) {
  const json schema = json::parse(TruckStateChannel("/lv/state").schema);
  const std::string offset = schema["properties"]["lane_offset_m"]["description"];
  const std::string law = schema["properties"]["lane_keeping_error_m"]["description"];
  EXPECT_NE(offset.find("rear axle"), std::string::npos);
  EXPECT_NE(law.find("not an offset"), std::string::npos);
}

TEST(ViewerChannels, EventsCommandsAndCentreStatusMatchTheirSchemas) {
  PlatoonEventRecord e{"FV2",
                       2,
                       Mode::kSafeStop,
                       Mode::kNormal,
                       kFaultPlatoonStop,
                       kFaultPlatoonStop,
                       "platoon stop requested"};
  const json ev = Check(PlatoonEventChannel("/events"), EncodePlatoonEvent(e, 42));
  EXPECT_EQ(ev["previous_mode"], "NORMAL");
  EXPECT_EQ(ev["mode"], "SAFE_STOP");
  CenterCommand c;
  c.sequence = 3;
  c.emergency_stop = true;
  EXPECT_EQ(
      Check(CenterCommandChannel("/center/command"), EncodeCenterCommand(c, 0))["emergency_stop"],
      true);
  CenterStatusRecord st;
  st.target_speed_mps = 1.0;
  st.trucks.push_back({"LV", 0, 0.05, false, 2.5, 100, 1});
  const json cs = Check(CenterStatusChannel("/center/status"), EncodeCenterStatus(st, 0));
  EXPECT_EQ(cs["trucks"][0]["truck"], "LV");
}

TEST(ViewerChannels, TransformCarriesYawAsAQuaternion) {
  const json t = Check(FrameTransformChannel("/tf"),
                       EncodeFrameTransform(0, "world", "lv", {1.0, 2.0, std::numbers::pi / 2}));
  EXPECT_NEAR(t["rotation"]["z"].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(t["rotation"]["w"].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_EQ(t["translation"]["y"], 2.0);
}

TEST(ViewerChannels, SceneHasLinesCubesAndLabels) {
  SceneEntity track{"track", "world", {{{{0, 0}, {1, 0}, {1, 1}}, {1, 1, 1, 1}, 0.02}}, {}, {}, {}};
  SceneEntity truck{"LV",
                    "world",
                    {},
                    {{{2, 3, 0.5}, 0.5, 0.2, 0.15, 0.1, {0, 1, 0, 1}}},
                    {{{2, 3, 0}, 0.3, "LV NORMAL", 12, {1, 1, 1, 1}}},
                    {{"mode", "NORMAL"}}};
  const std::vector<SceneEntity> entities = {track, truck};
  const json s = Check(SceneUpdateChannel("/trucks"), EncodeSceneUpdate(5, entities));
  ASSERT_EQ(s["entities"].size(), 2u);
  EXPECT_EQ(s["entities"][0]["lines"][0]["points"].size(), 3u);
  EXPECT_EQ(s["entities"][1]["cubes"][0]["size"]["x"], 0.5);
  EXPECT_EQ(s["entities"][1]["metadata"][0]["value"], "NORMAL");
  EXPECT_TRUE(SceneUpdateChannel("/track", true).latched);
}

TEST(ViewerChannels, ScanWritesNoReturnAsZeroAndItsAngles) {
  const std::vector<float> ranges = {1.0F, std::numeric_limits<float>::infinity(), NAN, 2.5F};
  const json s =
      Check(LaserScanChannel("/lv/lidar"), EncodeLaserScan(0, "lv", {0.3, 0, 0}, 0.0, 0.1, ranges));
  EXPECT_EQ(s["ranges"], json::array({1.0, 0.0, 0.0, 2.5}));
  EXPECT_NEAR(s["end_angle"].get<double>(), 0.3, 1e-12);
}

TEST(ViewerChannels, ImageBytesAreBase64) {
  const auto encoded = [](std::string text) {
    const std::vector<std::uint8_t> bytes(text.begin(), text.end());
    return json::parse(EncodeCompressedImage(0, "lv/camera", "jpeg", bytes))["data"];
  };
  EXPECT_EQ(encoded("Man"), "TWFu");
  EXPECT_EQ(encoded("Ma"), "TWE=");
  EXPECT_EQ(encoded("M"), "TQ==");
  EXPECT_EQ(encoded(""), "");
  const std::vector<std::uint8_t> high = {0xff, 0xfe, 0x00};
  const json image = Check(CompressedImageChannel("/lv/camera"),
                           EncodeCompressedImage(0, "lv/camera", "jpeg", high));
  EXPECT_EQ(image["data"], "//4A");
}

TEST(ViewerChannels, TruckTopicsAreLowerCase) {
  EXPECT_EQ(TruckTopic("FV1", "state"), "/fv1/state");
  EXPECT_EQ(TruckTopic("LV", "camera/lane"), "/lv/camera/lane");
}

}  // namespace
}  // namespace cyclops::comms::viewer
