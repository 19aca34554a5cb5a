#include "cyclops/perception/calibration.hpp"

#include <cmath>
#include <cstdlib>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

namespace cyclops::perception {
namespace {

cv::Mat ToGray(const cv::Mat& image) {
  if (image.channels() == 1) {
    return image;
  }
  cv::Mat gray;
  cv::cvtColor(image, gray, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return gray;
}

std::vector<cv::Point3f> BoardPoints(const ChessboardSpec& board) {
  std::vector<cv::Point3f> points;
  points.reserve(static_cast<std::size_t>(board.cols) * static_cast<std::size_t>(board.rows));
  const auto square = static_cast<float>(board.square_m);
  for (int r = 0; r < board.rows; ++r) {
    for (int c = 0; c < board.cols; ++c) {
      points.emplace_back(static_cast<float>(c) * square, static_cast<float>(r) * square, 0.0F);
    }
  }
  return points;
}

double SquaredDistanceSum(const std::vector<cv::Point2f>& measured,
                          const std::vector<cv::Point2f>& projected) {
  double sum = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const cv::Point2f d = measured[i] - projected[i];
    sum += static_cast<double>(d.dot(d));
  }
  return sum;
}

Status CheckInput(std::span<const cv::Mat> images, const ChessboardSpec& board,
                  const CalibrationOptions& options) {
  if (board.cols < 3 || board.rows < 3 || board.cols == board.rows) {
    // A square board is ambiguous under rotation, so the corner order could flip between views.
    return Status(StatusCode::kInvalidArgument,
                  "calibration: the board needs at least 3 x 3 inner corners and cols != rows");
  }
  if (!(board.square_m > 0.0) || !std::isfinite(board.square_m)) {
    return Status(StatusCode::kInvalidArgument, "calibration: square_m must be positive");
  }
  if (options.min_views < 3 || options.size_tolerance_px < 0) {
    return Status(StatusCode::kInvalidArgument,
                  "calibration: min_views must be at least 3 and size_tolerance_px not negative");
  }
  if (images.empty()) {
    return Status(StatusCode::kInvalidArgument, "calibration: no images");
  }
  for (std::size_t i = 0; i < images.size(); ++i) {
    const cv::Mat& image = images[i];
    if (image.empty() || image.depth() != CV_8U ||
        (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)) {
      return Status(StatusCode::kInvalidArgument,
                    "calibration: image " + std::to_string(i) + " is empty or not 8-bit gray/BGR");
    }
    if (std::abs(image.cols - images[0].cols) > options.size_tolerance_px ||
        std::abs(image.rows - images[0].rows) > options.size_tolerance_px) {
      return Status(StatusCode::kInvalidArgument, "calibration: image " + std::to_string(i) +
                                                      " is " + std::to_string(image.cols) + "x" +
                                                      std::to_string(image.rows) + ", image 0 is " +
                                                      std::to_string(images[0].cols) + "x" +
                                                      std::to_string(images[0].rows));
    }
  }
  return Status::Ok();
}

struct Fit {
  cv::Matx33d camera;
  cv::Mat distortion;
  std::vector<cv::Mat> rvecs;
  std::vector<cv::Mat> tvecs;
};

Fit FitBrown(const std::vector<std::vector<cv::Point3f>>& object,
             const std::vector<std::vector<cv::Point2f>>& image, cv::Size size) {
  Fit fit;
  cv::Mat camera;
  // OpenCV starts from homographies that ignore distortion; with a wide lens's strong barrel
  // (the trucks' k1 = -0.34 at f = 329 px) that start lands in a wrong minimum. A fit with k1
  // alone is well posed from that start and lands close enough for the full model to refine.
  cv::calibrateCamera(object, image, size, camera, fit.distortion, fit.rvecs, fit.tvecs,
                      cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST);
  // Then k1, k2, p1, p2, k3: the model the original trucks' calibrations use.
  cv::calibrateCamera(object, image, size, camera, fit.distortion, fit.rvecs, fit.tvecs,
                      cv::CALIB_USE_INTRINSIC_GUESS);
  fit.camera = static_cast<cv::Matx33d>(camera);
  return fit;
}

Fit FitFisheye(const std::vector<std::vector<cv::Point3f>>& object,
               const std::vector<std::vector<cv::Point2f>>& image, cv::Size size, bool check_cond) {
  const int base = cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_FIX_SKEW;
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-10);
  Fit fit;
  cv::Mat camera;
  const auto run = [&](int flags) {
    fit.rvecs.clear();
    fit.tvecs.clear();
    camera = cv::Mat();
    fit.distortion = cv::Mat();
    cv::fisheye::calibrate(object, image, size, camera, fit.distortion, fit.rvecs, fit.tvecs, flags,
                           criteria);
  };
  if (check_cond) {
    try {
      run(base | cv::fisheye::CALIB_CHECK_COND);
    } catch (const cv::Exception&) {
      // CHECK_COND throws on the first ill-conditioned view instead of dropping it; the views
      // are still usable together, so fall back to the unchecked fit.
      run(base);
    }
  } else {
    run(base);
  }
  fit.camera = static_cast<cv::Matx33d>(camera);
  return fit;
}

}  // namespace

cv::Matx33d CameraMatrix(const CameraIntrinsics& in) {
  return {in.fx_px, 0.0, in.cx_px, 0.0, in.fy_px, in.cy_px, 0.0, 0.0, 1.0};
}

cv::Mat DistortionCoefficients(const CameraIntrinsics& in) {
  if (in.model == LensModel::kBrown) {
    return (cv::Mat_<double>(1, 5) << in.k[0], in.k[1], in.p1, in.p2, in.k[2]);
  }
  return (cv::Mat_<double>(1, 4) << in.k[0], in.k[1], in.k[2], in.k[3]);
}

std::vector<cv::Point2f> FindChessboard(const cv::Mat& image, const ChessboardSpec& board,
                                        const CalibrationOptions& options) {
  const cv::Mat gray = ToGray(image);
  const cv::Size pattern(board.cols, board.rows);
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  std::vector<cv::Point2f> corners;
  double scale = 1.0;
  if (options.detect_max_width_px > 0 && gray.cols > options.detect_max_width_px) {
    scale = static_cast<double>(options.detect_max_width_px) / gray.cols;
    cv::Mat small;
    cv::resize(gray, small, cv::Size(), scale, scale, cv::INTER_AREA);
    if (!cv::findChessboardCorners(small, pattern, corners, flags)) {
      return {};
    }
    for (cv::Point2f& p : corners) {
      // Pixel centres sit at integer coordinates, so the scaling is about -0.5, not 0.
      p = (p + cv::Point2f(0.5F, 0.5F)) / static_cast<float>(scale) - cv::Point2f(0.5F, 0.5F);
    }
  } else if (!cv::findChessboardCorners(gray, pattern, corners, flags)) {
    return {};
  }
  const int half = options.subpix_half_window_px;
  cv::cornerSubPix(gray, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 40, 0.001));
  return corners;
}

Result<CalibrationResult> CalibrateChessboard(std::span<const cv::Mat> images,
                                              const ChessboardSpec& board, LensModel model,
                                              const CalibrationOptions& options) {
  if (Status s = CheckInput(images, board, options); !s.ok()) {
    return s;
  }
  CalibrationResult result;
  result.views.resize(images.size());
  const std::vector<cv::Point3f> board_points = BoardPoints(board);
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < images.size(); ++i) {
    result.views[i].corners_px = FindChessboard(images[i], board, options);
    result.views[i].found = !result.views[i].corners_px.empty();
    if (result.views[i].found) {
      object.push_back(board_points);
      image.push_back(result.views[i].corners_px);
      used.push_back(i);
    }
  }
  result.views_used = static_cast<int>(used.size());
  if (result.views_used < options.min_views) {
    return Status(StatusCode::kFailedPrecondition,
                  "calibration: the " + std::to_string(board.cols) + "x" +
                      std::to_string(board.rows) + " board was found in " +
                      std::to_string(result.views_used) + " of " + std::to_string(images.size()) +
                      " images; at least " + std::to_string(options.min_views) + " are needed");
  }

  const cv::Size size = images[0].size();
  Fit fit;
  try {
    fit = model == LensModel::kBrown ? FitBrown(object, image, size)
                                     : FitFisheye(object, image, size, options.fisheye_check_cond);
  } catch (const cv::Exception& e) {
    return Status(StatusCode::kInternal,
                  std::string("calibration: the solver failed: ") + e.what());
  }

  CameraIntrinsics& in = result.intrinsics;
  in.width_px = size.width;
  in.height_px = size.height;
  in.fx_px = fit.camera(0, 0);
  in.fy_px = fit.camera(1, 1);
  in.cx_px = fit.camera(0, 2);
  in.cy_px = fit.camera(1, 2);
  in.model = model;
  const cv::Mat d = fit.distortion.reshape(1, 1);
  if (model == LensModel::kBrown) {
    in.k = {d.at<double>(0), d.at<double>(1), d.at<double>(4), 0.0};
    in.p1 = d.at<double>(2);
    in.p2 = d.at<double>(3);
  } else {
    in.k = {d.at<double>(0), d.at<double>(1), d.at<double>(2), d.at<double>(3)};
    in.p1 = 0.0;
    in.p2 = 0.0;
  }

  // Our own residuals rather than the solvers' return values: the two solvers normalise theirs
  // differently, and the per-view figures are what tell a bad view from a bad model.
  const cv::Mat distortion = DistortionCoefficients(in);
  const cv::Matx33d camera = CameraMatrix(in);
  double total_sq = 0.0;
  std::size_t total_points = 0;
  for (std::size_t j = 0; j < used.size(); ++j) {
    std::vector<cv::Point2f> projected;
    if (model == LensModel::kBrown) {
      cv::projectPoints(object[j], fit.rvecs[j], fit.tvecs[j], camera, distortion, projected);
    } else {
      cv::fisheye::projectPoints(object[j], projected, fit.rvecs[j], fit.tvecs[j], camera,
                                 distortion);
    }
    const double sq = SquaredDistanceSum(image[j], projected);
    result.views[used[j]].rms_px = std::sqrt(sq / static_cast<double>(projected.size()));
    total_sq += sq;
    total_points += projected.size();
  }
  result.rms_px = std::sqrt(total_sq / static_cast<double>(total_points));
  return result;
}

cv::Mat Undistort(const cv::Mat& image, const CameraIntrinsics& intrinsics) {
  const cv::Matx33d camera = CameraMatrix(intrinsics);
  const cv::Mat distortion = DistortionCoefficients(intrinsics);
  cv::Mat out;
  if (intrinsics.model == LensModel::kBrown) {
    cv::undistort(image, out, camera, distortion, camera);
  } else {
    cv::fisheye::undistortImage(image, out, camera, distortion, camera, image.size());
  }
  return out;
}

}  // namespace cyclops::perception
