#pragma once

// Foxglove's well-known message types that Cyclops publishes, JSON-encoded: each channel's
// schema (JSON Schema, the subset of the type's fields we fill, with their meaning) and an
// encoder per type. A viewer recognises the type by its schema name and draws it (3D panel,
// image panel) without being told anything of Cyclops. The tests check these schemas against
// Foxglove's own (@foxglove/schemas).

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cyclops/comms/viewer/viewer_sink.hpp"

namespace cyclops::comms::viewer {

ChannelSpec FrameTransformChannel(std::string topic);
ChannelSpec SceneUpdateChannel(std::string topic, bool latched = false);
ChannelSpec LaserScanChannel(std::string topic);
ChannelSpec CompressedImageChannel(std::string topic);

// A pose in the plane: metres and radians (yaw about z, anticlockwise from x).
struct PlanarPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

struct Rgba {
  double r = 1.0;
  double g = 1.0;
  double b = 1.0;
  double a = 1.0;
};

std::string EncodeFrameTransform(std::int64_t stamp_ns, std::string_view parent_frame,
                                 std::string_view child_frame, const PlanarPose& pose,
                                 double z_m = 0.0);

struct ScenePoint {
  double x_m = 0.0;
  double y_m = 0.0;
};
struct SceneLine {
  std::vector<ScenePoint> points;  // a strip; a closed line repeats its first point
  Rgba color;
  double thickness_m = 0.02;
};
struct SceneCube {
  PlanarPose pose;  // of the box's centre
  double length_m = 0.0;
  double width_m = 0.0;
  double height_m = 0.0;
  double z_m = 0.0;  // of the centre
  Rgba color;
};
struct SceneText {
  PlanarPose pose;
  double z_m = 0.0;
  std::string text;
  double font_size_px = 14.0;
  Rgba color;
};
struct SceneEntity {
  std::string id;
  std::string frame_id = "world";
  std::vector<SceneLine> lines;
  std::vector<SceneCube> cubes;
  std::vector<SceneText> texts;
  std::vector<std::pair<std::string, std::string>> metadata;
};
std::string EncodeSceneUpdate(std::int64_t stamp_ns, std::span<const SceneEntity> entities);

// A planar scan: beam i at start_angle + i * step (anticlockwise, the frame's x axis is 0),
// its origin `origin` in `frame_id`. JSON has no NaN or infinity: a beam with no return (any
// value that is not finite) is written as 0, the RPLidar's own "no return".
std::string EncodeLaserScan(std::int64_t stamp_ns, std::string_view frame_id,
                            const PlanarPose& origin, double start_angle_rad, double step_rad,
                            std::span<const float> ranges_m);

// `format`: "jpeg" or "png"; `data` the compressed bytes (written base64, as JSON carries them).
std::string EncodeCompressedImage(std::int64_t stamp_ns, std::string_view frame_id,
                                  std::string_view format, std::span<const std::uint8_t> data);

}  // namespace cyclops::comms::viewer
