#pragma once

// The front camera: every pixel's ray, through the lens model, cast against the floor (its
// baked texture: mottle and the painted markings) and the vehicle bodies in view, shaded,
// exposed, vignetted, noised and optionally blurred into an 8-bit grey frame. The camera rides
// a vehicle on a flat floor, so each pixel's floor point in the vehicle frame is computed once;
// a frame costs a planar transform and one texture lookup per pixel, and a box intersection
// only for the pixels inside each box's outline.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <numbers>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <span>
#include <vector>

#include "cyclops/common/camera_model.hpp"
#include "cyclops/common/cpu_features.hpp"
#include "cyclops/common/geometry.hpp"
#include "cyclops/common/status.hpp"
#include "cyclops/sim/floor_texture.hpp"

namespace cyclops::sim {

// Where the camera sits on the tractor: metres from the rear axle's centre on the floor
// (forward, left, up), and its attitude. The defaults are what the original trucks' bird's-eye
// warp implies (shared/reference/original-implementation.md 2.2: its trapezoid spans
// 0.26-1.24 m ahead of the lidar): 26 cm up, pitched 14 degrees down, 4 cm ahead of the lidar.
struct CameraMount {
  double forward_m = 0.34;
  double left_m = 0.0;
  double height_m = 0.26;
  double pitch_down_rad = 14.0 * std::numbers::pi / 180.0;
  double yaw_rad = 0.0;
  double roll_rad = 0.0;

  bool operator==(const CameraMount&) const = default;
};

struct CameraConfig {
  CameraIntrinsics intrinsics = CameraIntrinsics::WideLens();
  CameraMount mount;
  double rate_hz = 30.0;
  // The optics, and what lies beyond the floor (8-bit, at exposure 1; the floor's own levels
  // are its FloorLook).
  double exposure = 1.0;            // multiplies every level; the sensor clips at 255
  double backdrop_level_dn = 45.0;  // beyond the floor: walls and the hall
  double floor_extent_m = 8.0;      // rays meeting the floor farther away see the backdrop
  double vignetting = 0.3;          // relative loss of brightness in the frame's corners
  double noise_dn = 2.0;            // sensor noise, one sigma
  double blur_px = 0.0;             // defocus, Gaussian sigma; 0 for none

  bool operator==(const CameraConfig&) const = default;
};

// A vehicle body as the camera sees it: an upright box.
struct SceneBox {
  Vec2 centre;
  double heading_rad = 0.0;
  double length_m = 0.0;
  double width_m = 0.0;
  double bottom_m = 0.0;
  double top_m = 0.0;
  double level_dn = 230.0;  // of its end faces; sides and top are shaded darker
};

// The same floor at less detail (FloorDetail::Far), for a camera to draw where the floor is
// more than `from_m` from its foot: beyond what perception reads closely, such as the lane
// detector's view.
struct FarFloor {
  const FloorTexture* floor = nullptr;  // none: the floor everywhere
  double from_m = 0.0;
};

class CameraRenderer {
 public:
  // The floors must outlive the renderer; several renderers may share them.
  CameraRenderer(const CameraConfig& config, const FloorTexture& floor, std::uint64_t seed,
                 FarFloor far = {});

  // Another camera of this kind (the same config and floor), with its own region and its own
  // draws of noise: it shares this one's per-pixel tables, so a platoon of like trucks keeps one
  // copy of them in cache.
  CameraRenderer Twin(std::uint64_t seed) const;

  const CameraConfig& config() const { return config_; }
  const CameraModel& model() const { return model_; }

  // The frame seen from a tractor whose rear axle is at `vehicle`, into `image` (CV_8UC1,
  // reallocated if needed). With a region set, only its pixels are drawn and the rest is 0,
  // unless `whole_frame`.
  void Render(const Pose2& vehicle, std::span<const SceneBox> boxes, cv::Mat& image,
              bool whole_frame = false);
  // The same into the renderer's own frame, valid until its next render (copies of the
  // renderer do not share it). With a region set, the pixels outside it are cleared only when
  // something else was drawn there (a whole frame, a blur, another region), not every frame:
  // 300 KB of memset a frame saved. A caller that must change the frame copies it.
  const cv::Mat& RenderFrame(const Pose2& vehicle, std::span<const SceneBox> boxes,
                             bool whole_frame = false);

  // Draw only where `mask` (CV_8UC1, the frame's size) is non-zero: the pixels a consumer
  // reads, such as the lane detector's bird's-eye remap and camera health's grid. The frame's
  // cost falls with the pixels drawn; what is drawn is unchanged. The mask's spans on a row are
  // drawn eight pixels at a time, with the gaps of up to 8 px between them (and of up to 2 px to
  // a pixel or two beside them); its isolated pixels, such as a sparse grid's, are drawn one by
  // one. The rest of the frame is 0. An empty mask draws all.
  // With blur the region grows by the kernel, so that blurred pixels see their neighbours.
  // A mask of another size or type is refused (and the whole frame drawn).
  [[nodiscard]] Status SetRegion(const cv::Mat& mask);

  // Whether Render may use vectors, or the widest it may use (on CPUs that have them;
  // the frames are the same bits either way, which tests check with this).
  void AllowVectors(bool allow);
  void AllowVectors(VectorWidth widest);

  // Where a world point (metres, z up from the floor) images, seen from `vehicle`: ground
  // truth for the perception tests.
  std::optional<Eigen::Vector2d> Project(const Pose2& vehicle,
                                         const Eigen::Vector3d& world_point) const;
  // The camera's position and attitude (world from camera) for a vehicle pose.
  Eigen::Vector3d CameraPosition(const Pose2& vehicle) const;
  Eigen::Matrix3d WorldFromCamera(const Pose2& vehicle) const;

 private:
  // The pixel rectangle [u0, u1) x [v0, v1) that can see a box; the whole frame when the box
  // reaches behind the camera or out of the lens's valid field; empty when it is wholly behind.
  struct PixelRect {
    int u0, v0, u1, v1;
  };
  PixelRect Outline(const Pose2& vehicle, const SceneBox& box) const;

  CameraConfig config_;
  CameraModel model_;
  const FloorTexture& floor_;
  FarFloor far_;
  Eigen::Matrix3d vehicle_from_camera_;
  // Pixels [begin, end) of a row (or of a list) that see one floor's detail (far: the far
  // floor). A pixel's floor is fixed by the mount, so pieces are found once.
  struct FloorPiece {
    int begin;
    int end;
    std::uint8_t far;
  };
  // What depends only on the lens, the mount and the optics, computed once and shared by twins.
  struct Tables {
    // Per pixel: the unit ray in the vehicle frame (NaN where the lens model is invalid), the
    // floor point it meets relative to the camera's foot in the vehicle frame (NaN for a ray
    // that sees the backdrop) and its distance along the ray, the vignetting gain, and what the
    // pixel sees where its ray misses the floor: the backdrop, or nothing (outside the lens's
    // image circle).
    std::vector<float> ray_x;
    std::vector<float> ray_y;
    std::vector<float> ray_z;
    std::vector<float> floor_x;
    std::vector<float> floor_y;
    std::vector<float> floor_t;
    // 1 where the floor point is drawn from the far floor; each row's pieces.
    std::vector<std::uint8_t> far;
    std::vector<std::vector<FloorPiece>> row_pieces;
    std::vector<float> gain;
    std::vector<float> base_level;
    // Every pixel's ray points ahead of the image plane (a field of view under 180 degrees).
    bool forward_only = true;
    // A run of Gaussian samples; each frame reads it from its own random start.
    std::vector<float> noise;
  };
  CameraRenderer(const CameraRenderer& kind, std::uint64_t seed);

  std::shared_ptr<const Tables> tables_;
  // Scratch for one row: the level each pixel sees, and how far along its ray.
  std::vector<float> row_levels_;
  std::vector<float> row_depth_;
  // Per row, the column runs [first, second) to draw: the mask's spans, short gaps between them
  // joined. Empty: the whole frame.
  using RowRuns = std::vector<std::pair<int, int>>;
  std::vector<RowRuns> region_;
  // The same pixels in the pieces that see one floor's detail.
  std::vector<std::vector<FloorPiece>> region_pieces_;
  // The region's isolated pixels, row by row (row v's are [row_first[v], row_first[v + 1])),
  // with their per-pixel tables gathered, so that a frame reads them in one contiguous pass.
  struct Scattered {
    std::vector<std::uint32_t> row_first;
    std::vector<std::uint16_t> column;
    std::vector<float> floor_x;
    std::vector<float> floor_y;
    std::vector<float> floor_t;
    std::vector<std::uint8_t> far;
    std::vector<float> gain;
    std::vector<float> base_level;
    std::vector<FloorPiece> pieces;  // of [0, column.size())
    // Scratch for a frame: each pixel's level and depth.
    std::vector<float> levels;
    std::vector<float> depth;
  };
  Scattered scattered_;
  // What the drawing of one frame shares: the floors' frames, the boxes, the noise draws.
  struct Frame;
  void RenderScattered(const Frame& frame, cv::Mat& image);
  // Where pixel `pixel`'s ray meets box k of the frame nearer than `depth`: that depth, and the
  // face's level.
  void HitBox(const Frame& frame, std::size_t k, std::size_t pixel, float& depth,
              float& level) const;
  void Draw(const Pose2& vehicle, std::span<const SceneBox> boxes, cv::Mat& image, bool whole_frame,
            bool clear_outside_region);
  std::uint64_t rng_state_;
  VectorWidth vectors_;
  // RenderFrame's frame, and whether it is 0 outside the region. A copy starts without one.
  struct OwnFrame {
    cv::Mat image;
    bool zero_outside_region = false;
    OwnFrame() = default;
    OwnFrame(const OwnFrame& /*other*/) {}
    OwnFrame& operator=(const OwnFrame& other) {
      if (this != &other) {
        image = cv::Mat();
        zero_outside_region = false;
      }
      return *this;
    }
    OwnFrame(OwnFrame&&) = default;
    OwnFrame& operator=(OwnFrame&&) = default;
    ~OwnFrame() = default;
  };
  OwnFrame own_;
};

}  // namespace cyclops::sim
