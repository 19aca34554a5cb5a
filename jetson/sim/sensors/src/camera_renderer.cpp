#include "cyclops/sim/camera_renderer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>

namespace cyclops::sim {
namespace {

constexpr int kMottleSize = 256;  // texels per side of each periodic octave
constexpr double kMottleFineM = 0.01;
constexpr double kMottleCoarseM = 0.08;
// Small enough to stay in cache; a frame reads it from a random start with a random stride.
constexpr std::size_t kNoiseSamples = 1 << 16;

std::vector<float> ValueNoise(std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(static_cast<std::size_t>(kMottleSize) * kMottleSize);
  for (float& x : v) {
    x = u(rng);
  }
  return v;
}

// Bilinear, periodic lookup in a kMottleSize^2 table at `scale_m` per texel. Floats suffice:
// the texture's phase only has to be continuous, not exact.
inline float Periodic(const float* table, float x_m, float y_m, float inv_scale) {
  const float gx = x_m * inv_scale;
  const float gy = y_m * inv_scale;
  auto fx = static_cast<std::int32_t>(gx);
  auto fy = static_cast<std::int32_t>(gy);
  fx -= static_cast<float>(fx) > gx ? 1 : 0;
  fy -= static_cast<float>(fy) > gy ? 1 : 0;
  const float ax = gx - static_cast<float>(fx);
  const float ay = gy - static_cast<float>(fy);
  constexpr std::int32_t kMask = kMottleSize - 1;
  const std::int32_t ix = fx & kMask;
  const std::int32_t iy = fy & kMask;
  const auto at = [&](std::int32_t i, std::int32_t j) {
    return table[((j & kMask) * kMottleSize) + (i & kMask)];
  };
  const float top = at(ix, iy) + ax * (at(ix + 1, iy) - at(ix, iy));
  const float bottom = at(ix, iy + 1) + ax * (at(ix + 1, iy + 1) - at(ix, iy + 1));
  return top + ay * (bottom - top);
}

std::uint64_t SplitMix(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Shading of a box face by its axis (0 end faces, 1 sides, 2 top): a soft light from above
// and behind the camera.
constexpr std::array<float, 3> kFaceShade = {1.0f, 0.78f, 0.9f};

}  // namespace

CameraRenderer::CameraRenderer(const CameraConfig& config, const PaintMap& paint,
                               std::uint64_t seed)
    : config_(config), model_(config.intrinsics), paint_(paint), rng_state_(seed) {
  const CameraMount& m = config_.mount;
  // A level camera looking along the vehicle's x: camera x is the vehicle's -y, camera y its
  // -z, the optical axis its x. Then pitch about the vehicle's y, yaw about its z, and roll
  // about the optical axis.
  Eigen::Matrix3d level;
  level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  vehicle_from_camera_ = Eigen::AngleAxisd(m.yaw_rad, Eigen::Vector3d::UnitZ()).matrix() *
                         Eigen::AngleAxisd(m.pitch_down_rad, Eigen::Vector3d::UnitY()).matrix() *
                         level * Eigen::AngleAxisd(m.roll_rad, Eigen::Vector3d::UnitZ()).matrix();

  const CameraIntrinsics& in = config_.intrinsics;
  const auto pixels =
      static_cast<std::size_t>(in.width_px) * static_cast<std::size_t>(in.height_px);
  ray_x_.resize(pixels);
  ray_y_.resize(pixels);
  ray_z_.resize(pixels);
  floor_x_.resize(pixels);
  floor_y_.resize(pixels);
  gain_.resize(pixels);
  const double corner = std::hypot(std::max(in.cx_px, in.width_px - 1 - in.cx_px),
                                   std::max(in.cy_px, in.height_px - 1 - in.cy_px));
  for (int v = 0; v < in.height_px; ++v) {
    for (int u = 0; u < in.width_px; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width_px) +
                            static_cast<std::size_t>(u);
      const auto ray = model_.Unproject({u, v});
      const float nan = std::numeric_limits<float>::quiet_NaN();
      ray_x_[i] = ray_y_[i] = ray_z_[i] = floor_x_[i] = floor_y_[i] = nan;
      if (ray) {
        forward_only_ = forward_only_ && ray->z() > 0.0;
        const Eigen::Vector3d d = vehicle_from_camera_ * *ray;
        ray_x_[i] = static_cast<float>(d.x());
        ray_y_[i] = static_cast<float>(d.y());
        ray_z_[i] = static_cast<float>(d.z());
        if (d.z() < 0.0) {
          const double t = -m.height_m / d.z();
          if (t * std::hypot(d.x(), d.y()) < config_.floor_extent_m) {
            floor_x_[i] = static_cast<float>(t * d.x());
            floor_y_[i] = static_cast<float>(t * d.y());
          }
        }
      }
      const double rho = std::hypot(u - in.cx_px, v - in.cy_px) / corner;
      gain_[i] = static_cast<float>(config_.exposure * (1.0 - config_.vignetting * rho * rho));
    }
  }

  std::mt19937_64 rng(seed ^ 0xC0FFEEull);
  mottle_fine_ = ValueNoise(rng);
  mottle_coarse_ = ValueNoise(rng);
  noise_.resize(kNoiseSamples);
  std::normal_distribution<float> gauss(0.0f, static_cast<float>(config_.noise_dn));
  for (float& n : noise_) {
    n = config_.noise_dn > 0.0 ? gauss(rng) : 0.0f;
  }
}

Eigen::Vector3d CameraRenderer::CameraPosition(const Pose2& vehicle) const {
  const CameraMount& m = config_.mount;
  const Vec2 p = vehicle.position + m.forward_m * UnitVector(vehicle.heading_rad) +
                 m.left_m * LeftNormal(vehicle.heading_rad);
  return {p.x_m, p.y_m, m.height_m};
}

Eigen::Matrix3d CameraRenderer::WorldFromCamera(const Pose2& vehicle) const {
  return Eigen::AngleAxisd(vehicle.heading_rad, Eigen::Vector3d::UnitZ()).matrix() *
         vehicle_from_camera_;
}

std::optional<Eigen::Vector2d> CameraRenderer::Project(const Pose2& vehicle,
                                                       const Eigen::Vector3d& world_point) const {
  const Eigen::Vector3d in_camera =
      WorldFromCamera(vehicle).transpose() * (world_point - CameraPosition(vehicle));
  return model_.Project(in_camera);
}

float CameraRenderer::FloorLevel(double x_m, double y_m) const {
  const auto xf = static_cast<float>(x_m);
  const auto yf = static_cast<float>(y_m);
  const float mottle =
      0.6f * Periodic(mottle_fine_.data(), xf, yf, static_cast<float>(1.0 / kMottleFineM)) +
      0.4f * Periodic(mottle_coarse_.data(), xf, yf, static_cast<float>(1.0 / kMottleCoarseM));
  const float floor = static_cast<float>(config_.floor_level_dn) *
                      (1.0f + static_cast<float>(config_.floor_mottle) * mottle);
  const float paint = paint_.Sample(x_m, y_m);
  return floor + paint * (static_cast<float>(config_.paint_level_dn) - floor);
}

namespace {

// A box in its own frame: the camera's position and ray direction there, and its half sizes.
struct LocalBox {
  float ox, oy, oz;  // camera position relative to the box centre (z from the box's mid-height)
  float c, s;        // rotation into the box frame
  float hx, hy, hz;
  float level;
};

// Nearest entry distance along the ray, and the entry face's axis; infinity on a miss.
inline float SlabHit(const LocalBox& b, float dx, float dy, float dz, int* axis) {
  const float lx = b.c * dx + b.s * dy;
  const float ly = -b.s * dx + b.c * dy;
  float t_near = 0.0f;
  float t_far = std::numeric_limits<float>::infinity();
  int entry = -1;
  const std::array<float, 3> o = {b.ox, b.oy, b.oz};
  const std::array<float, 3> d = {lx, ly, dz};
  const std::array<float, 3> h = {b.hx, b.hy, b.hz};
  for (int k = 0; k < 3; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (std::fabs(d[i]) < 1e-12f) {
      if (std::fabs(o[i]) > h[i]) {
        return std::numeric_limits<float>::infinity();
      }
      continue;
    }
    const float inv = 1.0f / d[i];
    float t0 = (-h[i] - o[i]) * inv;
    float t1 = (h[i] - o[i]) * inv;
    if (t0 > t1) {
      std::swap(t0, t1);
    }
    if (t0 > t_near) {
      t_near = t0;
      entry = k;
    }
    t_far = std::min(t_far, t1);
    if (t_near > t_far) {
      return std::numeric_limits<float>::infinity();
    }
  }
  if (entry < 0) {
    return std::numeric_limits<float>::infinity();  // the camera is inside: not a view
  }
  *axis = entry;
  return t_near;
}

}  // namespace

CameraRenderer::PixelRect CameraRenderer::Outline(const Pose2& vehicle, const SceneBox& box) const {
  const CameraIntrinsics& in = config_.intrinsics;
  const PixelRect whole{0, 0, in.width_px, in.height_px};
  const Eigen::Matrix3d camera_from_world = WorldFromCamera(vehicle).transpose();
  const Eigen::Vector3d camera = CameraPosition(vehicle);
  const Vec2 along = 0.5 * box.length_m * UnitVector(box.heading_rad);
  const Vec2 across = 0.5 * box.width_m * LeftNormal(box.heading_rad);
  // Points along every edge, not just the corners: a fisheye bends straight edges outwards.
  constexpr int kSteps = 8;
  double u_min = std::numeric_limits<double>::infinity();
  double v_min = u_min;
  double u_max = -u_min;
  double v_max = -u_min;
  int behind = 0;
  int samples = 0;
  const auto corner = [&](int i) {
    const double a = (i & 1) != 0 ? 1.0 : -1.0;
    const double b = (i & 2) != 0 ? 1.0 : -1.0;
    const Vec2 p = box.centre + a * along + b * across;
    return Eigen::Vector3d(p.x_m, p.y_m, (i & 4) != 0 ? box.top_m : box.bottom_m);
  };
  for (int i = 0; i < 8; ++i) {
    for (const int bit : {1, 2, 4}) {
      if ((i & bit) != 0) {
        continue;
      }
      const Eigen::Vector3d p0 = corner(i);
      const Eigen::Vector3d p1 = corner(i | bit);
      for (int k = 0; k <= kSteps; ++k) {
        const Eigen::Vector3d p = p0 + (p1 - p0) * (static_cast<double>(k) / kSteps);
        const Eigen::Vector3d in_camera = camera_from_world * (p - camera);
        ++samples;
        if (in_camera.z() <= 0.0) {
          ++behind;
          continue;
        }
        const auto pixel = model_.Project(in_camera);
        if (!pixel) {
          return whole;
        }
        u_min = std::min(u_min, pixel->x());
        u_max = std::max(u_max, pixel->x());
        v_min = std::min(v_min, pixel->y());
        v_max = std::max(v_max, pixel->y());
      }
    }
  }
  if (behind == samples && forward_only_) {
    return {0, 0, 0, 0};  // wholly behind the image plane, where no pixel's ray goes
  }
  if (behind > 0) {
    return whole;
  }
  // Two pixels of margin for the bending between samples.
  const auto clamp_to = [](double x, int hi) {
    return static_cast<int>(std::clamp(x, 0.0, static_cast<double>(hi)));
  };
  return {clamp_to(u_min - 2.0, in.width_px), clamp_to(v_min - 2.0, in.height_px),
          clamp_to(u_max + 3.0, in.width_px), clamp_to(v_max + 3.0, in.height_px)};
}

void CameraRenderer::SetRegion(const cv::Mat& mask) {
  region_.clear();
  if (mask.empty()) {
    return;
  }
  cv::Mat grown = mask;
  if (config_.blur_px > 0.0) {
    const int r = static_cast<int>(std::ceil(4.0 * config_.blur_px));
    cv::dilate(mask, grown, cv::getStructuringElement(cv::MORPH_RECT, {2 * r + 1, 2 * r + 1}));
  }
  region_.resize(static_cast<std::size_t>(grown.rows));
  for (int v = 0; v < grown.rows; ++v) {
    const std::uint8_t* row = grown.ptr<std::uint8_t>(v);
    auto& spans = region_[static_cast<std::size_t>(v)];
    for (int u = 0; u < grown.cols;) {
      if (row[u] == 0) {
        ++u;
        continue;
      }
      const int start = u;
      while (u < grown.cols && row[u] != 0) {
        ++u;
      }
      spans.emplace_back(start, u);
    }
  }
}

void CameraRenderer::Render(const Pose2& vehicle, std::span<const SceneBox> boxes, cv::Mat& image,
                            bool whole_frame) {
  const CameraIntrinsics& in = config_.intrinsics;
  image.create(in.height_px, in.width_px, CV_8UC1);
  const bool sparse = !whole_frame && !region_.empty();
  if (sparse) {
    image.setTo(0);
  }
  const std::vector<std::pair<int, int>> whole_row = {{0, in.width_px}};
  const Eigen::Vector3d c = CameraPosition(vehicle);
  const double cos_h = std::cos(vehicle.heading_rad);
  const double sin_h = std::sin(vehicle.heading_rad);
  const auto cos_f = static_cast<float>(cos_h);
  const auto sin_f = static_cast<float>(sin_h);

  std::vector<LocalBox> local;
  std::vector<PixelRect> rects;
  local.reserve(boxes.size());
  rects.reserve(boxes.size());
  for (const SceneBox& b : boxes) {
    const double cs = std::cos(b.heading_rad);
    const double sn = std::sin(b.heading_rad);
    const double dx = c.x() - b.centre.x_m;
    const double dy = c.y() - b.centre.y_m;
    local.push_back({static_cast<float>(cs * dx + sn * dy), static_cast<float>(-sn * dx + cs * dy),
                     static_cast<float>(c.z() - 0.5 * (b.bottom_m + b.top_m)),
                     static_cast<float>(cs), static_cast<float>(sn),
                     static_cast<float>(0.5 * b.length_m), static_cast<float>(0.5 * b.width_m),
                     static_cast<float>(0.5 * (b.top_m - b.bottom_m)),
                     static_cast<float>(b.level_dn)});
    rects.push_back(Outline(vehicle, b));
  }

  const auto backdrop = static_cast<float>(config_.backdrop_level_dn);
  const auto height = static_cast<float>(c.z());
  const std::size_t noise_start = SplitMix(rng_state_) % (kNoiseSamples / 2);
  const std::size_t noise_stride = 1 + SplitMix(rng_state_) % 7;
  std::size_t noise_index = noise_start;
  for (int v = 0; v < in.height_px; ++v) {
    std::uint8_t* row = image.ptr<std::uint8_t>(v);
    for (const auto& [u_begin, u_end] : sparse ? region_[static_cast<std::size_t>(v)] : whole_row) {
      for (int u = u_begin; u < u_end; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width_px) +
                              static_cast<std::size_t>(u);
        const float rx = ray_x_[i];
        if (std::isnan(rx)) {
          row[u] = 0;  // outside the lens's image circle
          continue;
        }
        const float fx = floor_x_[i];
        const bool sees_floor = !std::isnan(fx);
        float level = sees_floor ? -1.0f : backdrop;  // -1: the floor, shaded below
        float t_best = std::numeric_limits<float>::infinity();
        for (std::size_t k = 0; k < local.size(); ++k) {
          const PixelRect& rect = rects[k];
          if (u < rect.u0 || u >= rect.u1 || v < rect.v0 || v >= rect.v1) {
            continue;
          }
          const float ry = ray_y_[i];
          const float rz = ray_z_[i];
          if (sees_floor && !std::isfinite(t_best)) {
            t_best = -height / rz;
          }
          int axis = 0;
          const float t =
              SlabHit(local[k], cos_f * rx - sin_f * ry, sin_f * rx + cos_f * ry, rz, &axis);
          if (t < t_best) {
            t_best = t;
            level = local[k].level * kFaceShade[static_cast<std::size_t>(axis)];
          }
        }
        if (level < 0.0f) {
          const auto fxd = static_cast<double>(fx);
          const auto fyd = static_cast<double>(floor_y_[i]);
          level = FloorLevel(c.x() + cos_h * fxd - sin_h * fyd, c.y() + sin_h * fxd + cos_h * fyd);
        }
        const float value = level * gain_[i] + noise_[noise_index];
        noise_index += noise_stride;
        if (noise_index >= kNoiseSamples) {
          noise_index -= kNoiseSamples;
        }
        // Non-negative after the clamp, so adding a half and truncating rounds, without the libm
        // call that lround is per pixel.
        const float clipped = std::clamp(value, 0.0f, 255.0f) + 0.5f;
        row[u] = static_cast<std::uint8_t>(clipped);  // NOLINT(bugprone-incorrect-roundings)
      }
    }
  }
  if (config_.blur_px > 0.0) {
    cv::GaussianBlur(image, image, cv::Size(0, 0), config_.blur_px);
  }
}

}  // namespace cyclops::sim
