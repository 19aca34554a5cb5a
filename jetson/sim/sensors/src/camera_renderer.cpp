#include "cyclops/sim/camera_renderer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>

#include "camera_renderer_kernels.hpp"

namespace cyclops::sim {
namespace {

using expose::ExposeOne;
using expose::kNoiseSamples;
using expose::kNoiseWrap;
using expose::kOutsideLens;
using expose::NoiseWalk;

std::uint64_t SplitMix(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Levels exposed into 8-bit pixels, by the vector kernels where there are any.
void Expose(const float* level, const float* gain, const NoiseWalk& noise, std::size_t pixel, int n,
            const expose::Kernels* vectors, std::uint8_t* out) {
  if (vectors != nullptr) {
    vectors->run(level, gain, noise, pixel, n, out);
    return;
  }
  for (int i = 0; i < n; ++i) {
    ExposeOne(level[i], gain[i], *noise.At(pixel + static_cast<std::size_t>(i)), out + i);
  }
}

// Pieces of [begin, end) in which `far` does not change.
template <typename Piece>
void AppendPieces(const std::uint8_t* far, int begin, int end, std::vector<Piece>& out) {
  for (int a = begin; a < end;) {
    int b = a + 1;
    while (b < end && far[b] == far[a]) {
      ++b;
    }
    out.push_back({a, b, far[a]});
    a = b;
  }
}

// Shading of a box face by its axis (0 end faces, 1 sides, 2 top): a soft light from above
// and behind the camera.
constexpr std::array<float, 3> kFaceShade = {1.0f, 0.78f, 0.9f};

}  // namespace

CameraRenderer::CameraRenderer(const CameraConfig& config, const FloorTexture& floor,
                               std::uint64_t seed, FarFloor far)
    : config_(config),
      model_(config.intrinsics),
      floor_(floor),
      far_(far),
      rng_state_(seed),
      vectors_(CpuVectorWidth()) {
  const CameraMount& m = config_.mount;
  // A level camera looking along the vehicle's x: camera x is the vehicle's -y, camera y its
  // -z, the optical axis its x. Then pitch about the vehicle's y, yaw about its z, and roll
  // about the optical axis.
  Eigen::Matrix3d level;
  level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  vehicle_from_camera_ = Eigen::AngleAxisd(m.yaw_rad, Eigen::Vector3d::UnitZ()).matrix() *
                         Eigen::AngleAxisd(m.pitch_down_rad, Eigen::Vector3d::UnitY()).matrix() *
                         level * Eigen::AngleAxisd(m.roll_rad, Eigen::Vector3d::UnitZ()).matrix();

  auto tables = std::make_shared<Tables>();
  Tables& tb = *tables;
  const CameraIntrinsics& in = config_.intrinsics;
  const auto pixels =
      static_cast<std::size_t>(in.width_px) * static_cast<std::size_t>(in.height_px);
  tb.ray_x.resize(pixels);
  tb.ray_y.resize(pixels);
  tb.ray_z.resize(pixels);
  tb.floor_x.resize(pixels);
  tb.floor_y.resize(pixels);
  tb.floor_t.resize(pixels);
  tb.gain.resize(pixels);
  tb.base_level.resize(pixels);
  tb.far.assign(pixels, 0);
  row_levels_.resize(static_cast<std::size_t>(in.width_px));
  row_depth_.resize(static_cast<std::size_t>(in.width_px));
  const double corner = std::hypot(std::max(in.cx_px, in.width_px - 1 - in.cx_px),
                                   std::max(in.cy_px, in.height_px - 1 - in.cy_px));
  for (int v = 0; v < in.height_px; ++v) {
    for (int u = 0; u < in.width_px; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width_px) +
                            static_cast<std::size_t>(u);
      const auto ray = model_.Unproject({u, v});
      const float nan = std::numeric_limits<float>::quiet_NaN();
      tb.ray_x[i] = tb.ray_y[i] = tb.ray_z[i] = tb.floor_x[i] = tb.floor_y[i] = nan;
      tb.floor_t[i] = std::numeric_limits<float>::infinity();
      if (ray) {
        tb.forward_only = tb.forward_only && ray->z() > 0.0;
        const Eigen::Vector3d d = vehicle_from_camera_ * *ray;
        tb.ray_x[i] = static_cast<float>(d.x());
        tb.ray_y[i] = static_cast<float>(d.y());
        tb.ray_z[i] = static_cast<float>(d.z());
        if (d.z() < 0.0) {
          const double t = -m.height_m / d.z();
          const double reach_m = t * std::hypot(d.x(), d.y());
          if (reach_m < config_.floor_extent_m) {
            tb.floor_x[i] = static_cast<float>(t * d.x());
            tb.floor_y[i] = static_cast<float>(t * d.y());
            tb.floor_t[i] = static_cast<float>(t);
            tb.far[i] = far_.floor != nullptr && reach_m > far_.from_m ? 1 : 0;
          }
        }
      }
      const double rho = std::hypot(u - in.cx_px, v - in.cy_px) / corner;
      tb.gain[i] = static_cast<float>(config_.exposure * (1.0 - config_.vignetting * rho * rho));
      tb.base_level[i] = ray ? static_cast<float>(config_.backdrop_level_dn) : kOutsideLens;
    }
  }

  tb.row_pieces.resize(static_cast<std::size_t>(in.height_px));
  for (std::size_t v = 0; v < tb.row_pieces.size(); ++v) {
    AppendPieces(tb.far.data() + v * static_cast<std::size_t>(in.width_px), 0, in.width_px,
                 tb.row_pieces[v]);
  }

  std::mt19937_64 rng(seed ^ 0xC0FFEEull);
  tb.noise.resize(kNoiseSamples + kNoiseWrap);
  std::normal_distribution<float> gauss(0.0f, static_cast<float>(config_.noise_dn));
  for (std::size_t i = 0; i < kNoiseSamples; ++i) {
    tb.noise[i] = config_.noise_dn > 0.0 ? gauss(rng) : 0.0f;
  }
  std::copy_n(tb.noise.begin(), kNoiseWrap, tb.noise.begin() + kNoiseSamples);
  tables_ = std::move(tables);
}

CameraRenderer::CameraRenderer(const CameraRenderer& kind, std::uint64_t seed)
    : config_(kind.config_),
      model_(kind.model_),
      floor_(kind.floor_),
      far_(kind.far_),
      vehicle_from_camera_(kind.vehicle_from_camera_),
      tables_(kind.tables_),
      row_levels_(kind.row_levels_.size()),
      row_depth_(kind.row_depth_.size()),
      rng_state_(seed),
      vectors_(kind.vectors_) {}

void CameraRenderer::AllowVectors(bool allow) {
  AllowVectors(allow ? VectorWidth::k512 : VectorWidth::kNone);
}

void CameraRenderer::AllowVectors(VectorWidth widest) {
  vectors_ = AtMostCpus(widest);
}

CameraRenderer CameraRenderer::Twin(std::uint64_t seed) const {
  return {*this, seed};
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

namespace {

// A box in its own frame: the camera's position and ray direction there, and its half sizes.
struct LocalBox {
  float ox, oy, oz;  // camera position relative to the box centre (z from the box's mid-height)
  float c, s;        // rotation into the box frame
  float hx, hy, hz;
  float level;
};

// A pixel's floor point in a floor texture's texel coordinates is affine in its offset from
// the camera's foot in the vehicle frame.
struct FloorFrame {
  const FloorTexture* floor;
  float gx0, gy0, c, s;
};

// Samples the floor for the pieces' pixels: fx, fy, otherwise and out are indexed as they are.
template <typename Piece>
void SamplePieces(const std::array<FloorFrame, 2>& floors, std::span<const Piece> pieces,
                  const float* fx, const float* fy, const float* otherwise, float* out) {
  for (const Piece& p : pieces) {
    const FloorFrame& f = floors[p.far];
    f.floor->SampleRotated(f.gx0, f.gy0, f.c, f.s, fx + p.begin, fy + p.begin, otherwise + p.begin,
                           p.end - p.begin, out + p.begin);
  }
}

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
  const Tables& tb = *tables_;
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
  // A box whose corners are all behind the image plane is, all of it: no pixel of a lens under
  // 180 degrees sees it. So are the trucks behind this one, half the boxes of a platoon.
  if (tb.forward_only) {
    bool corners_behind = true;
    for (int i = 0; i < 8 && corners_behind; ++i) {
      corners_behind = (camera_from_world * (corner(i) - camera)).z() <= 0.0;
    }
    if (corners_behind) {
      return {0, 0, 0, 0};
    }
  }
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
  if (behind == samples && tb.forward_only) {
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

Status CameraRenderer::SetRegion(const cv::Mat& mask) {
  region_.clear();
  own_.zero_outside_region = false;
  region_pieces_.clear();
  scattered_ = {};
  if (mask.empty()) {
    return Status::Ok();
  }
  const CameraIntrinsics& in = config_.intrinsics;
  if (mask.type() != CV_8UC1 || mask.cols != in.width_px || mask.rows != in.height_px) {
    return {StatusCode::kInvalidArgument,
            "a camera region must be an 8-bit mask of the frame's " + std::to_string(in.width_px) +
                "x" + std::to_string(in.height_px) + " pixels, not " + std::to_string(mask.cols) +
                "x" + std::to_string(mask.rows) + " of type " + std::to_string(mask.type())};
  }
  cv::Mat grown = mask;
  if (config_.blur_px > 0.0) {
    const int r = static_cast<int>(std::ceil(4.0 * config_.blur_px));
    cv::dilate(mask, grown, cv::getStructuringElement(cv::MORPH_RECT, {2 * r + 1, 2 * r + 1}));
  }
  // The floor is sampled and exposed eight pixels at a time along a run, and one at a time,
  // for about three times the cost, where pixels stand alone. So a run of 8 px or more is drawn
  // as a run, with gaps of up to 8 px to the next; a shorter piece joins a run up to 2 px away,
  // and otherwise is drawn pixel by pixel. A one-pixel gap always joins: a bird's-eye view's
  // near rows read every other pixel.
  constexpr int kRunPx = 8;
  constexpr int kRunGapPx = 8;
  constexpr int kShortGapPx = 2;
  const Tables& tb = *tables_;
  Scattered& sc = scattered_;
  region_.resize(static_cast<std::size_t>(grown.rows));
  RowRuns spans;
  for (int v = 0; v < grown.rows; ++v) {
    sc.row_first.push_back(static_cast<std::uint32_t>(sc.column.size()));
    const std::uint8_t* row = grown.ptr<std::uint8_t>(v);
    spans.clear();
    for (int u = 0; u < grown.cols;) {
      if (row[u] == 0) {
        ++u;
        continue;
      }
      const int start = u;
      while (u < grown.cols && row[u] != 0) {
        ++u;
      }
      if (!spans.empty() && start - spans.back().second <= 1) {
        spans.back().second = u;
      } else {
        spans.emplace_back(start, u);
      }
    }
    RowRuns& runs = region_[static_cast<std::size_t>(v)];
    // Spans too short to be runs, not yet joined to one: drawn alone unless a run comes near.
    std::vector<std::pair<int, int>> alone;
    const auto scatter = [&](const std::pair<int, int>& span) {
      for (int u = span.first; u < span.second; ++u) {
        sc.column.push_back(static_cast<std::uint16_t>(u));
      }
    };
    for (const auto& span : spans) {
      const bool is_run = span.second - span.first >= kRunPx;
      const int gap = runs.empty() ? grown.cols : span.first - runs.back().second;
      if (alone.empty() && !runs.empty() && gap <= (is_run ? kRunGapPx : kShortGapPx)) {
        runs.back().second = span.second;
        continue;
      }
      if (!is_run) {
        alone.push_back(span);
        continue;
      }
      int start = span.first;
      while (!alone.empty() && start - alone.back().second <= kShortGapPx) {
        start = alone.back().first;
        alone.pop_back();
      }
      if (alone.empty() && !runs.empty() && start - runs.back().second <= kRunGapPx) {
        runs.back().second = span.second;
      } else {
        std::for_each(alone.begin(), alone.end(), scatter);
        runs.emplace_back(start, span.second);
      }
      alone.clear();
    }
    std::for_each(alone.begin(), alone.end(), scatter);
  }
  sc.row_first.push_back(static_cast<std::uint32_t>(sc.column.size()));
  for (int v = 0; v < grown.rows; ++v) {
    const std::size_t base = static_cast<std::size_t>(v) * static_cast<std::size_t>(grown.cols);
    for (std::uint32_t k = sc.row_first[static_cast<std::size_t>(v)];
         k < sc.row_first[static_cast<std::size_t>(v) + 1]; ++k) {
      const std::size_t i = base + sc.column[k];
      sc.floor_x.push_back(tb.floor_x[i]);
      sc.floor_y.push_back(tb.floor_y[i]);
      sc.floor_t.push_back(tb.floor_t[i]);
      sc.far.push_back(tb.far[i]);
      sc.gain.push_back(tb.gain[i]);
      sc.base_level.push_back(tb.base_level[i]);
    }
  }
  sc.levels.resize(sc.column.size());
  sc.depth.resize(sc.column.size());
  AppendPieces(sc.far.data(), 0, static_cast<int>(sc.far.size()), sc.pieces);
  region_pieces_.resize(region_.size());
  for (std::size_t v = 0; v < region_.size(); ++v) {
    const std::uint8_t* far = tb.far.data() + v * static_cast<std::size_t>(grown.cols);
    for (const auto& [begin, end] : region_[v]) {
      AppendPieces(far, begin, end, region_pieces_[v]);
    }
  }
  return Status::Ok();
}

struct CameraRenderer::Frame {
  std::array<FloorFrame, 2> floors;
  std::vector<LocalBox> boxes;
  std::vector<PixelRect> rects;
  NoiseWalk noise;
  float cos_h, sin_h;
};

void CameraRenderer::Render(const Pose2& vehicle, std::span<const SceneBox> boxes, cv::Mat& image,
                            bool whole_frame) {
  Draw(vehicle, boxes, image, whole_frame, true);
}

const cv::Mat& CameraRenderer::RenderFrame(const Pose2& vehicle, std::span<const SceneBox> boxes,
                                           bool whole_frame) {
  const bool clear = !own_.zero_outside_region;
  Draw(vehicle, boxes, own_.image, whole_frame, clear);
  own_.zero_outside_region = !whole_frame && !region_.empty() && !(config_.blur_px > 0.0);
  return own_.image;
}

void CameraRenderer::Draw(const Pose2& vehicle, std::span<const SceneBox> boxes, cv::Mat& image,
                          bool whole_frame, bool clear_outside_region) {
  const Tables& tb = *tables_;
  const expose::Kernels* vectors = expose::VectorKernels(vectors_);
  const CameraIntrinsics& in = config_.intrinsics;
  image.create(in.height_px, in.width_px, CV_8UC1);
  const bool sparse = !whole_frame && !region_.empty();
  if (sparse && clear_outside_region) {
    image.setTo(0);
  }
  const RowRuns whole_row{{0, in.width_px}};
  const Eigen::Vector3d c = CameraPosition(vehicle);
  const double cos_h = std::cos(vehicle.heading_rad);
  const double sin_h = std::sin(vehicle.heading_rad);

  Frame frame{{},
              {},
              {},
              {tb.noise.data(), SplitMix(rng_state_) % kNoiseSamples},
              static_cast<float>(cos_h),
              static_cast<float>(sin_h)};
  frame.boxes.reserve(boxes.size());
  frame.rects.reserve(boxes.size());
  for (const SceneBox& b : boxes) {
    const double cs = std::cos(b.heading_rad);
    const double sn = std::sin(b.heading_rad);
    const double dx = c.x() - b.centre.x_m;
    const double dy = c.y() - b.centre.y_m;
    frame.boxes.push_back(
        {static_cast<float>(cs * dx + sn * dy), static_cast<float>(-sn * dx + cs * dy),
         static_cast<float>(c.z() - 0.5 * (b.bottom_m + b.top_m)), static_cast<float>(cs),
         static_cast<float>(sn), static_cast<float>(0.5 * b.length_m),
         static_cast<float>(0.5 * b.width_m), static_cast<float>(0.5 * (b.top_m - b.bottom_m)),
         static_cast<float>(b.level_dn)});
    frame.rects.push_back(Outline(vehicle, b));
  }
  const auto frame_of = [&](const FloorTexture& f) {
    const double inv_texel = 1.0 / f.texel_m();
    return FloorFrame{&f, static_cast<float>((c.x() - f.origin_x_m()) * inv_texel - 0.5),
                      static_cast<float>((c.y() - f.origin_y_m()) * inv_texel - 0.5),
                      static_cast<float>(cos_h * inv_texel), static_cast<float>(sin_h * inv_texel)};
  };
  frame.floors = {frame_of(floor_), frame_of(far_.floor ? *far_.floor : floor_)};
  for (int v = 0; v < in.height_px; ++v) {
    std::uint8_t* row = image.ptr<std::uint8_t>(v);
    const std::size_t base = static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width_px);
    const RowRuns& runs = sparse ? region_[static_cast<std::size_t>(v)] : whole_row;
    // The floor, or the backdrop beyond it.
    SamplePieces(frame.floors,
                 std::span<const FloorPiece>(sparse ? region_pieces_[static_cast<std::size_t>(v)]
                                                    : tb.row_pieces[static_cast<std::size_t>(v)]),
                 tb.floor_x.data() + base, tb.floor_y.data() + base, tb.base_level.data() + base,
                 row_levels_.data());
    for (const auto& [u_begin, u_end] : runs) {
      const std::size_t first = base + static_cast<std::size_t>(u_begin);
      // The bodies in front of that, nearest first.
      bool depth_ready = false;
      for (std::size_t k = 0; k < frame.boxes.size(); ++k) {
        const PixelRect& rect = frame.rects[k];
        const int lo = std::max(u_begin, rect.u0);
        const int hi = std::min(u_end, rect.u1);
        if (v < rect.v0 || v >= rect.v1 || lo >= hi) {
          continue;
        }
        if (!depth_ready) {
          std::copy(tb.floor_t.begin() + static_cast<std::ptrdiff_t>(first),
                    tb.floor_t.begin() + static_cast<std::ptrdiff_t>(base) + u_end,
                    row_depth_.begin() + u_begin);
          depth_ready = true;
        }
        for (int u = lo; u < hi; ++u) {
          const auto at = static_cast<std::size_t>(u);
          HitBox(frame, k, base + at, row_depth_[at], row_levels_[at]);
        }
      }
      // Exposed, vignetted and noised.
      Expose(row_levels_.data() + u_begin, tb.gain.data() + first, frame.noise, first,
             u_end - u_begin, vectors, row + u_begin);
    }
  }
  if (sparse) {
    RenderScattered(frame, image);
  }
  if (config_.blur_px > 0.0) {
    cv::GaussianBlur(image, image, cv::Size(0, 0), config_.blur_px);
  }
}

void CameraRenderer::HitBox(const Frame& frame, std::size_t k, std::size_t pixel, float& depth,
                            float& level) const {
  const Tables& tb = *tables_;
  const float rx = tb.ray_x[pixel];
  if (std::isnan(rx)) {
    return;
  }
  const float ry = tb.ray_y[pixel];
  int axis = 0;
  const float t = SlabHit(frame.boxes[k], frame.cos_h * rx - frame.sin_h * ry,
                          frame.sin_h * rx + frame.cos_h * ry, tb.ray_z[pixel], &axis);
  if (t < depth) {
    depth = t;
    level = frame.boxes[k].level * kFaceShade[static_cast<std::size_t>(axis)];
  }
}

void CameraRenderer::RenderScattered(const Frame& frame, cv::Mat& image) {
  Scattered& sc = scattered_;
  const expose::Kernels* vectors = expose::VectorKernels(vectors_);
  const auto n = static_cast<int>(sc.column.size());
  if (n == 0) {
    return;
  }
  SamplePieces(frame.floors, std::span<const FloorPiece>(sc.pieces), sc.floor_x.data(),
               sc.floor_y.data(), sc.base_level.data(), sc.levels.data());
  const int width = image.cols;
  // Depths start at the floor's, in the rows that any box reaches.
  int v_lo = image.rows;
  int v_hi = 0;
  for (const PixelRect& rect : frame.rects) {
    if (rect.u0 < rect.u1 && rect.v0 < rect.v1) {
      v_lo = std::min(v_lo, rect.v0);
      v_hi = std::max(v_hi, rect.v1);
    }
  }
  if (v_lo < v_hi) {
    std::copy(sc.floor_t.begin() + sc.row_first[static_cast<std::size_t>(v_lo)],
              sc.floor_t.begin() + sc.row_first[static_cast<std::size_t>(v_hi)],
              sc.depth.begin() + sc.row_first[static_cast<std::size_t>(v_lo)]);
  }
  for (std::size_t k = 0; k < frame.boxes.size(); ++k) {
    const PixelRect& rect = frame.rects[k];
    if (rect.u0 >= rect.u1) {
      continue;
    }
    for (int v = rect.v0; v < rect.v1; ++v) {
      const auto row = static_cast<std::size_t>(v);
      const std::size_t base = row * static_cast<std::size_t>(width);
      for (std::uint32_t j = sc.row_first[row]; j < sc.row_first[row + 1]; ++j) {
        const int u = sc.column[j];
        if (u < rect.u0 || u >= rect.u1) {
          continue;
        }
        HitBox(frame, k, base + static_cast<std::size_t>(u), sc.depth[j], sc.levels[j]);
      }
    }
  }
  for (int v = 0; v < image.rows; ++v) {
    const auto row = static_cast<std::size_t>(v);
    std::uint8_t* out = image.ptr<std::uint8_t>(v);
    const std::size_t base = row * static_cast<std::size_t>(width);
    std::uint32_t j = sc.row_first[row];
    const std::uint32_t end = sc.row_first[row + 1];
    if (vectors != nullptr) {
      j += static_cast<std::uint32_t>(vectors->scattered(sc.levels.data() + j, sc.gain.data() + j,
                                                         frame.noise, base, sc.column.data() + j,
                                                         static_cast<int>(end - j), out));
    }
    for (; j < end; ++j) {
      const std::size_t u = sc.column[j];
      ExposeOne(sc.levels[j], sc.gain[j], *frame.noise.At(base + u), out + u);
    }
  }
}

}  // namespace cyclops::sim
