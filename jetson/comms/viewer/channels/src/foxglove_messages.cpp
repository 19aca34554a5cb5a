#include "cyclops/comms/viewer/foxglove_messages.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "base64.hpp"
#include "json_schema.hpp"
#include "json_time.hpp"

namespace cyclops::comms::viewer {
namespace {

using nlohmann::json;
namespace s = schema;

ChannelSpec Channel(std::string topic, const char* schema_name, std::string schema_text,
                    bool latched = false) {
  ChannelSpec c;
  c.topic = std::move(topic);
  c.schema_name = schema_name;
  c.schema = std::move(schema_text);
  c.latched = latched;
  return c;
}

json Vec3(double x, double y, double z) {
  return {{"x", x}, {"y", y}, {"z", z}};
}

// A rotation by `yaw` about z.
json YawQuaternion(double yaw_rad) {
  return {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(yaw_rad / 2)}, {"w", std::cos(yaw_rad / 2)}};
}

json PoseJson(const PlanarPose& p, double z_m) {
  return {{"position", Vec3(p.x_m, p.y_m, z_m)}, {"orientation", YawQuaternion(p.yaw_rad)}};
}

json ColorJson(const Rgba& c) {
  return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}};
}

json Unused() {
  return s::ArrayOf({{"type", "object"}}, "not used by Cyclops: always empty");
}

const std::string& FrameTransformSchema() {
  static const std::string text = s::Text(
      s::Object({{"timestamp", s::Time("when the transform was true")},
                 {"parent_frame_id", s::String("the parent frame ('world': the track's frame)")},
                 {"child_frame_id", s::String("the child frame: a truck's rear axle ('lv') or "
                                              "its trailer's axle ('lv/trailer')")},
                 {"translation", s::Vector3("the child's origin in the parent, m")},
                 {"rotation", s::Quaternion("the child's orientation in the parent")}},
                "A transform between two frames"),
      "foxglove.FrameTransform");
  return text;
}

const std::string& SceneUpdateSchema() {
  static const std::string text = [] {
    const json line =
        s::Object({{"type", s::Integer("0: LINE_STRIP")},
                   {"pose", s::Pose("origin of the points")},
                   {"thickness", s::Number("m")},
                   {"scale_invariant", s::Boolean("false: thickness in metres")},
                   {"points", s::ArrayOf(s::Vector3("point"), "the line's points, m")},
                   {"color", s::Color("the line's colour")},
                   {"colors", s::ArrayOf(s::Color("unused"), "empty: one colour")},
                   {"indices", s::ArrayOf(s::Integer("unused"), "empty: every point in order")}},
                  "a painted lane line", "foxglove.LinePrimitive");
    const json cube =
        s::Object({{"pose", s::Pose("the box's centre")},
                   {"size", s::Vector3("length, width, height, m")},
                   {"color", s::Color("by mode: NORMAL green, DEGRADED amber, SAFE_STOP orange, "
                                      "EMERGENCY_STOP red, unknown grey")}},
                  "a tractor or trailer body", "foxglove.CubePrimitive");
    const json label = s::Object({{"pose", s::Pose("where the label sits")},
                                  {"billboard", s::Boolean("true: faces the camera")},
                                  {"font_size", s::Number("px")},
                                  {"scale_invariant", s::Boolean("true: size in px")},
                                  {"color", s::Color("text colour")},
                                  {"text", s::String("the truck's name and mode")}},
                                 "a label", "foxglove.TextPrimitive");
    const json pair = s::Object({{"key", s::String("key")}, {"value", s::String("value")}},
                                "metadata", "foxglove.KeyValuePair");
    const json duration = s::Object(
        {{"sec", s::Integer("seconds")}, {"nsec", s::Integer("nanoseconds")}}, "0: forever");
    const json entity = s::Object({{"timestamp", s::Time("when the entity was true")},
                                   {"frame_id", s::String("its frame ('world')")},
                                   {"id", s::String("'track', or the truck's name")},
                                   {"lifetime", duration},
                                   {"frame_locked", s::Boolean("false")},
                                   {"metadata", s::ArrayOf(pair, "e.g. the truck's mode")},
                                   {"arrows", Unused()},
                                   {"cubes", s::ArrayOf(cube, "a truck's tractor and trailer")},
                                   {"spheres", Unused()},
                                   {"cylinders", Unused()},
                                   {"lines", s::ArrayOf(line, "the track's lane lines")},
                                   {"triangles", Unused()},
                                   {"texts", s::ArrayOf(label, "labels")},
                                   {"models", Unused()}},
                                  "one thing in the scene", "foxglove.SceneEntity");
    return s::Text(s::Object({{"deletions", Unused()},
                              {"entities", s::ArrayOf(entity,
                                                      "the entities, each replacing the "
                                                      "one of its id")}},
                             "An update to the entities of a 3D scene"),
                   "foxglove.SceneUpdate");
  }();
  return text;
}

const std::string& LaserScanSchema() {
  static const std::string text = s::Text(
      s::Object({{"timestamp", s::Time("when the revolution completed")},
                 {"frame_id", s::String("the truck's frame ('lv': its rear axle)")},
                 {"pose", s::Pose("the lidar's place on the truck")},
                 {"start_angle", s::Number("bearing of the first beam, rad, anticlockwise")},
                 {"end_angle", s::Number("bearing of the last beam, rad")},
                 {"ranges", s::ArrayOf(s::Number("m"), "ranges at equal steps, m; 0: no return")},
                 {"intensities", s::ArrayOf(s::Number("unused"), "empty")}},
                "One revolution of a truck's lidar (RPLidar A3: one plane)"),
      "foxglove.LaserScan");
  return text;
}

const std::string& CompressedImageSchema() {
  static const std::string text =
      s::Text(s::Object({{"timestamp", s::Time("when the frame was captured")},
                         {"frame_id", s::String("the camera's frame ('lv/camera')")},
                         {"data",
                          [] {
                            json d = s::String("the compressed image, base64");
                            d["contentEncoding"] = "base64";
                            return d;
                          }()},
                         {"format", s::String("'jpeg'")}},
                        "A camera frame, or the lane detector's picture of it"),
              "foxglove.CompressedImage");
  return text;
}

}  // namespace

ChannelSpec FrameTransformChannel(std::string topic) {
  return Channel(std::move(topic), "foxglove.FrameTransform", FrameTransformSchema());
}
ChannelSpec SceneUpdateChannel(std::string topic, bool latched) {
  return Channel(std::move(topic), "foxglove.SceneUpdate", SceneUpdateSchema(), latched);
}
ChannelSpec LaserScanChannel(std::string topic) {
  return Channel(std::move(topic), "foxglove.LaserScan", LaserScanSchema());
}
ChannelSpec CompressedImageChannel(std::string topic) {
  return Channel(std::move(topic), "foxglove.CompressedImage", CompressedImageSchema());
}

std::string EncodeFrameTransform(std::int64_t stamp_ns, std::string_view parent_frame,
                                 std::string_view child_frame, const PlanarPose& pose, double z_m) {
  return json{{"timestamp", JsonTime(stamp_ns)},
              {"parent_frame_id", parent_frame},
              {"child_frame_id", child_frame},
              {"translation", Vec3(pose.x_m, pose.y_m, z_m)},
              {"rotation", YawQuaternion(pose.yaw_rad)}}
      .dump();
}

std::string EncodeSceneUpdate(std::int64_t stamp_ns, std::span<const SceneEntity> entities) {
  json out_entities = json::array();
  const json identity = PoseJson({}, 0.0);
  for (const SceneEntity& e : entities) {
    json lines = json::array();
    for (const SceneLine& l : e.lines) {
      json points = json::array();
      for (const ScenePoint& p : l.points) {
        points.push_back(Vec3(p.x_m, p.y_m, 0.0));
      }
      lines.push_back({{"type", 0},
                       {"pose", identity},
                       {"thickness", l.thickness_m},
                       {"scale_invariant", false},
                       {"points", std::move(points)},
                       {"color", ColorJson(l.color)},
                       {"colors", json::array()},
                       {"indices", json::array()}});
    }
    json cubes = json::array();
    for (const SceneCube& c : e.cubes) {
      cubes.push_back({{"pose", PoseJson(c.pose, c.z_m)},
                       {"size", Vec3(c.length_m, c.width_m, c.height_m)},
                       {"color", ColorJson(c.color)}});
    }
    json texts = json::array();
    for (const SceneText& t : e.texts) {
      texts.push_back({{"pose", PoseJson(t.pose, t.z_m)},
                       {"billboard", true},
                       {"font_size", t.font_size_px},
                       {"scale_invariant", true},
                       {"color", ColorJson(t.color)},
                       {"text", t.text}});
    }
    json metadata = json::array();
    for (const auto& [key, value] : e.metadata) {
      metadata.push_back({{"key", key}, {"value", value}});
    }
    out_entities.push_back({{"timestamp", JsonTime(stamp_ns)},
                            {"frame_id", e.frame_id},
                            {"id", e.id},
                            {"lifetime", {{"sec", 0}, {"nsec", 0}}},
                            {"frame_locked", false},
                            {"metadata", std::move(metadata)},
                            {"arrows", json::array()},
                            {"cubes", std::move(cubes)},
                            {"spheres", json::array()},
                            {"cylinders", json::array()},
                            {"lines", std::move(lines)},
                            {"triangles", json::array()},
                            {"texts", std::move(texts)},
                            {"models", json::array()}});
  }
  return json{{"deletions", json::array()}, {"entities", std::move(out_entities)}}.dump();
}

std::string EncodeLaserScan(std::int64_t stamp_ns, std::string_view frame_id,
                            const PlanarPose& origin, double start_angle_rad, double step_rad,
                            std::span<const float> ranges_m) {
  json ranges = json::array();
  for (const float r : ranges_m) {
    // To the millimetre: the lidar resolves no finer, and the file is a third the size.
    ranges.push_back(std::isfinite(r) ? std::round(static_cast<double>(r) * 1e3) * 1e-3 : 0.0);
  }
  const double end = ranges_m.empty()
                         ? start_angle_rad
                         : start_angle_rad + step_rad * static_cast<double>(ranges_m.size() - 1);
  return json{
      {"timestamp", JsonTime(stamp_ns)}, {"frame_id", frame_id}, {"pose", PoseJson(origin, 0.0)},
      {"start_angle", start_angle_rad},  {"end_angle", end},     {"ranges", std::move(ranges)},
      {"intensities", json::array()}}
      .dump();
}

std::string EncodeCompressedImage(std::int64_t stamp_ns, std::string_view frame_id,
                                  std::string_view format, std::span<const std::uint8_t> data) {
  // The image's base64 is most of the message and needs no escaping: appended as it is,
  // rather than scanned character by character by the JSON writer.
  std::string out =
      json{{"timestamp", JsonTime(stamp_ns)}, {"frame_id", frame_id}, {"format", format}}.dump();
  out.pop_back();  // the closing brace
  out += R"(,"data":")";
  out += Base64(data);
  out += "\"}";
  return out;
}

}  // namespace cyclops::comms::viewer
