#include "cyclops/common/camera_model.hpp"

#include <Eigen/LU>
#include <cmath>
#include <numbers>

namespace cyclops {
namespace {

// Solves f(x) = target for x in [0, hi] where f is increasing there with f(0) = 0: Newton steps,
// kept inside a shrinking bracket so that a bad step degrades to bisection.
template <typename F, typename DF>
double SolveIncreasing(F f, DF df, double target, double hi) {
  double lo = 0.0;
  double x = target;  // a fine first guess: every model here is the identity near 0
  for (int i = 0; i < 100; ++i) {
    if (!(x > lo && x < hi)) {
      x = 0.5 * (lo + hi);
    }
    const double residual = f(x) - target;
    if (residual > 0.0) {
      hi = x;
    } else {
      lo = x;
    }
    const double slope = df(x);
    const double next = slope > 0.0 ? x - residual / slope : 0.5 * (lo + hi);
    if (std::fabs(next - x) <= 1e-15 * std::max(1.0, x) || hi - lo <= 1e-15) {
      return next;
    }
    x = next;
  }
  return x;
}

// The first x in (0, limit] where an increasing-from-zero map stops increasing, or `limit`.
template <typename DF>
double FirstFold(DF df, double limit) {
  constexpr int kSteps = 20000;
  double prev = 0.0;
  for (int i = 1; i <= kSteps; ++i) {
    const double x = limit * i / kSteps;
    if (df(x) <= 0.0) {
      double lo = prev;
      double hi = x;
      for (int j = 0; j < 60; ++j) {
        const double mid = 0.5 * (lo + hi);
        (df(mid) > 0.0 ? lo : hi) = mid;
      }
      return lo;
    }
    prev = x;
  }
  return limit;
}

}  // namespace

CameraIntrinsics CameraIntrinsics::OriginalTruck(int truck_id) {
  // shared/reference/original-implementation.md section 2.1; trucks beyond FV2 get the code
  // default.
  struct Calibration {
    double f, k1, k2, k3;
  };
  constexpr std::array<Calibration, 4> kCalibrations = {{
      {329.10805843346054, -0.34335984453339752, 0.14676511736197059, -0.032260115806245951},
      {325.45672218217680, -0.35139098089507653, 0.15748570446604712, -0.037408338000060472},
      {332.03782768352386, -0.33140950145477255, 0.12372697252401374, -0.022529125535951176},
      {329.18100682757097, -0.32566540239089398, 0.11504807178349362, -0.021908791800876997},
  }};
  const Calibration& c =
      kCalibrations[truck_id >= 0 && truck_id < 3 ? static_cast<std::size_t>(truck_id)
                                                  : kCalibrations.size() - 1];
  CameraIntrinsics in;
  in.fx_px = c.f;
  in.fy_px = c.f;
  in.model = LensModel::kBrown;
  in.k = {c.k1, c.k2, c.k3, 0.0};
  return in;
}

CameraIntrinsics CameraIntrinsics::WideLens() {
  CameraIntrinsics in;
  in.fx_px = 329.10805843346054;
  in.fy_px = 329.10805843346054;
  in.model = LensModel::kKannalaBrandt;
  in.k = {-0.023496, -0.009217, 0.0, 0.0};
  return in;
}

Status CameraIntrinsics::Validate() const {
  if (width_px <= 0 || height_px <= 0) {
    return Status(StatusCode::kInvalidArgument, "camera: width and height must be positive");
  }
  if (!(fx_px > 0.0) || !(fy_px > 0.0) || !std::isfinite(fx_px) || !std::isfinite(fy_px)) {
    return Status(StatusCode::kInvalidArgument, "camera: focal lengths must be positive");
  }
  if (!(cx_px >= 0.0 && cx_px <= width_px && cy_px >= 0.0 && cy_px <= height_px)) {
    return Status(StatusCode::kInvalidArgument, "camera: the principal point is off the image");
  }
  for (const double ki : k) {
    if (!std::isfinite(ki)) {
      return Status(StatusCode::kInvalidArgument, "camera: distortion terms must be finite");
    }
  }
  return Status::Ok();
}

CameraModel::CameraModel(const CameraIntrinsics& intrinsics) : intrinsics_(intrinsics) {
  const auto& k = intrinsics_.k;
  if (intrinsics_.model == LensModel::kBrown) {
    // d/dr of r (1 + k1 r^2 + k2 r^4 + k3 r^6); 89 degrees off axis at most (r = tan 89).
    const auto slope = [&](double r) {
      const double r2 = r * r;
      return 1.0 + r2 * (3.0 * k[0] + r2 * (5.0 * k[1] + r2 * 7.0 * k[2]));
    };
    max_radius_ = FirstFold(slope, std::tan(89.0 * std::numbers::pi / 180.0));
    max_theta_rad_ = std::atan(max_radius_);
  } else {
    const auto slope = [&](double t) {
      const double t2 = t * t;
      return 1.0 + t2 * (3.0 * k[0] + t2 * (5.0 * k[1] + t2 * (7.0 * k[2] + t2 * 9.0 * k[3])));
    };
    max_theta_rad_ = FirstFold(slope, std::numbers::pi * 0.999);
  }
}

Eigen::Vector2d CameraModel::DistortBrown(const Eigen::Vector2d& p) const {
  const auto& in = intrinsics_;
  const double x = p.x();
  const double y = p.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (in.k[0] + r2 * (in.k[1] + r2 * in.k[2]));
  return {x * radial + 2.0 * in.p1 * x * y + in.p2 * (r2 + 2.0 * x * x),
          y * radial + in.p1 * (r2 + 2.0 * y * y) + 2.0 * in.p2 * x * y};
}

double CameraModel::DistortAngle(double t) const {
  const auto& k = intrinsics_.k;
  const double t2 = t * t;
  return t * (1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}

std::optional<Eigen::Vector2d> CameraModel::Project(const Eigen::Vector3d& point) const {
  const auto& in = intrinsics_;
  Eigen::Vector2d distorted;
  if (in.model == LensModel::kBrown) {
    if (!(point.z() > 0.0)) {
      return std::nullopt;
    }
    const Eigen::Vector2d normalised(point.x() / point.z(), point.y() / point.z());
    if (normalised.norm() > max_radius_) {
      return std::nullopt;
    }
    distorted = DistortBrown(normalised);
  } else {
    const double r_xy = std::hypot(point.x(), point.y());
    const double theta = std::atan2(r_xy, point.z());
    if (theta > max_theta_rad_ || point.norm() == 0.0) {
      return std::nullopt;
    }
    distorted = Eigen::Vector2d::Zero();
    if (r_xy > 0.0) {
      distorted = Eigen::Vector2d(point.x(), point.y()) * (DistortAngle(theta) / r_xy);
    }
  }
  return Eigen::Vector2d(in.fx_px * distorted.x() + in.cx_px, in.fy_px * distorted.y() + in.cy_px);
}

std::optional<Eigen::Vector3d> CameraModel::Unproject(const Eigen::Vector2d& pixel) const {
  const auto& in = intrinsics_;
  const Eigen::Vector2d distorted((pixel.x() - in.cx_px) / in.fx_px,
                                  (pixel.y() - in.cy_px) / in.fy_px);
  const double rd = distorted.norm();
  if (rd == 0.0) {
    return Eigen::Vector3d::UnitZ();
  }
  const auto& k = in.k;
  if (in.model == LensModel::kKannalaBrandt) {
    if (rd > DistortAngle(max_theta_rad_)) {
      return std::nullopt;
    }
    const auto slope = [&](double t) {
      const double t2 = t * t;
      return 1.0 + t2 * (3.0 * k[0] + t2 * (5.0 * k[1] + t2 * (7.0 * k[2] + t2 * 9.0 * k[3])));
    };
    const double theta =
        SolveIncreasing([&](double t) { return DistortAngle(t); }, slope, rd, max_theta_rad_);
    const double s = std::sin(theta) / rd;
    return Eigen::Vector3d(distorted.x() * s, distorted.y() * s, std::cos(theta));
  }

  // Brown: the radial part alone first (monotonic inside the valid disk), then Newton on the
  // full model for the tangential terms.
  const auto radial_map = [&](double r) {
    const double r2 = r * r;
    return r * (1.0 + r2 * (k[0] + r2 * (k[1] + r2 * k[2])));
  };
  const auto radial_slope = [&](double r) {
    const double r2 = r * r;
    return 1.0 + r2 * (3.0 * k[0] + r2 * (5.0 * k[1] + r2 * 7.0 * k[2]));
  };
  if (rd > radial_map(max_radius_)) {
    return std::nullopt;
  }
  Eigen::Vector2d p = distorted * (SolveIncreasing(radial_map, radial_slope, rd, max_radius_) / rd);
  if (in.p1 != 0.0 || in.p2 != 0.0) {
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector2d residual = DistortBrown(p) - distorted;
      if (residual.norm() < 1e-15) {
        break;
      }
      // The Jacobian by central differences: the model is smooth and this runs once per pixel.
      constexpr double kH = 1e-7;
      Eigen::Matrix2d jacobian;
      jacobian.col(0) = (DistortBrown(p + Eigen::Vector2d(kH, 0.0)) -
                         DistortBrown(p - Eigen::Vector2d(kH, 0.0))) /
                        (2.0 * kH);
      jacobian.col(1) = (DistortBrown(p + Eigen::Vector2d(0.0, kH)) -
                         DistortBrown(p - Eigen::Vector2d(0.0, kH))) /
                        (2.0 * kH);
      p -= jacobian.inverse() * residual;
    }
    if ((DistortBrown(p) - distorted).norm() > 1e-9 || p.norm() > max_radius_) {
      return std::nullopt;
    }
  }
  return Eigen::Vector3d(p.x(), p.y(), 1.0).normalized();
}

}  // namespace cyclops
