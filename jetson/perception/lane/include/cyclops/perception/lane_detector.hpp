#pragma once

// The lane detector (paper III-A, done with the checks the original lacked): the raw frame to
// a metric bird's-eye view in one remap, blur, binarisation that follows the local brightness,
// a histogram search for each line's base limited to where a line can be, sliding windows (or
// a search around the previous fit), 2nd-order fits y(x) in the vehicle frame, sanity checks
// that give a confidence, temporal filtering, and a lost state instead of reused old fits.
//
// Dynamic ROI: the preceding trailer, seen by the lidar, hides the floor behind it and smears
// its white body over the bird's-eye view's far rows. kRows cuts every row beyond the
// trailer's face (the original's scheme); kWedge masks only the floor the trailer can cover as
// seen from the camera (the wedge from the lens through the face's edges), so the lane lines
// beside a close trailer still count. Both apply to the histogram search too.
//
// The cost does not depend on how many pixels are white: the windows and the band around a
// prior fit sum only their own spans of each row (a few dozen pixels), not the whole view.

#include <array>
#include <iosfwd>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cyclops/common/config.hpp"
#include "cyclops/common/param_spec.hpp"
#include "cyclops/perception/birds_eye.hpp"
#include "cyclops/perception/roi_mode.hpp"
#include "cyclops/perception/view_binariser.hpp"

namespace cyclops::perception {

enum class Binarisation { kGlobal, kAdaptive };

struct LaneDetectorParams {
  // The lane as painted: centre-to-centre distance of its two lines, and a line's width.
  double lane_width_m = 0.35;
  double line_width_m = 0.02;

  // A colour frame becomes grey in the bird's-eye view with these weights (blue, green, red):
  // luma by default; a road with yellow paint on light concrete wants blue subtracted.
  std::array<double, 3> colour_weights_bgr = {0.114, 0.587, 0.299};
  int blur_kernel_px = 5;  // Gaussian, odd; 1 for none
  Binarisation binarisation = Binarisation::kAdaptive;
  double global_threshold_dn = 128.0;
  // Adaptive: a pixel is paint if it exceeds the mean of the box around it by the offset.
  double adaptive_box_m = 0.10;
  double adaptive_offset_dn = 30.0;

  // Bases: each line's base is looked for in the bottom `histogram_fraction` of the visible
  // rows, only where the line can be: from `base_inner` to `base_outer` lane widths to its side
  // of the truck's axis, with at least `base_min_fill` of those rows white in its column.
  double histogram_fraction = 0.5;
  double base_inner = 0.1;
  double base_outer = 1.0;
  double base_min_fill = 0.15;

  int windows = 9;
  double window_margin_m = 0.05;  // half width
  int window_min_px = 12;         // white pixels that recentre a window
  double prior_margin_m = 0.04;   // search around the previous frame's fit

  // A line needs this many sample rows over this much of the floor; shorter spans fit a
  // straight line, since a curvature over a few centimetres is noise.
  int min_samples = 8;
  double min_span_m = 0.08;
  double curve_span_m = 0.25;
  double outlier_m = 0.015;
  // Behind a close trailer a line shows over a few decimetres, too short to see its curvature;
  // the curvature found in earlier frames then holds, with this weight (normal-equation units:
  // pixel count x m^4; a full 1 m span of line carries about 17), and yields to the data as the
  // view opens.
  double curvature_prior_weight = 0.5;

  // Sanity checks.
  double width_tolerance = 0.25;     // of lane_width_m, at the near and far ends
  double parallel_tolerance = 0.15;  // width change along the span, of lane_width_m
  double max_curvature_per_m = 1.0;  // the tightest track radius is 4.9 m; 1 m is absurd
  double max_residual_m = 0.01;

  // Outputs at the preview distance (vehicle frame: ahead of the rear axle); the original's
  // preview row is 1.04 m ahead of its lidar.
  double preview_m = 1.34;
  double smoothing = 1.0;      // weight of a new measurement in the filtered outputs
  double lost_after_s = 0.25;  // no valid frame for this long: the lane is lost

  RoiMode roi_mode = RoiMode::kWedge;
  double roi_margin_m = 0.03;  // kept clear around the trailer's face and wedge

  Status Validate() const;
};

// Every numeric key of the section `lane_detector`, its unit and range (docs/params.md); the
// enums and the colour weights are read beside it.
const ParamTable<LaneDetectorParams>& LaneDetectorParamTable();

// Reads the detector's keys (all optional, over `defaults`), refusing unknown ones.
Result<LaneDetectorParams> ParseLaneDetectorParams(const ConfigNode& node,
                                                   const LaneDetectorParams& defaults = {});
// The values in force as YAML that ParseLaneDetectorParams reads back, `indent` spaces in.
void WriteLaneDetectorParamsYaml(std::ostream& out, const LaneDetectorParams& params, int indent);

// The preceding trailer's rear face as the lidar measures it, in the vehicle frame.
struct Occluder {
  double face_x_m = 0.0;  // ahead of the origin
  double face_y_m = 0.0;  // of the face's centre
  double width_m = 0.0;
};

// y(x) = c0 + c1·x + c2·x², vehicle frame, metres.
struct LanePolynomial {
  std::array<double, 3> c = {0.0, 0.0, 0.0};
  double At(double x_m) const { return c[0] + (c[1] + c[2] * x_m) * x_m; }
  double Slope(double x_m) const { return c[1] + 2.0 * c[2] * x_m; }
  double Curvature(double x_m) const;
};

struct LaneLine {
  bool found = false;
  LanePolynomial fit;
  int samples = 0;
  double residual_m = 0.0;
  double x_near_m = 0.0;  // the span of floor its samples cover
  double x_far_m = 0.0;
};

enum class LaneState { kSearching, kTracking, kLost };
const char* ToString(LaneState state);

struct LaneDetection {
  double stamp_s = 0.0;
  bool valid = false;  // this frame passed the checks
  LaneState state = LaneState::kSearching;
  std::string reject_reason;  // why this frame is not valid
  LaneLine left;
  LaneLine right;
  LanePolynomial centre;
  double confidence = 0.0;  // 0..1
  // Filtered outputs (meaningful while valid): the truck's offset from the centre path at
  // the preview point (left positive), its heading relative to the path there, the path's
  // curvature, and the bearing of the path's preview point from the origin.
  double preview_error_m = 0.0;
  double heading_error_rad = 0.0;
  double curvature_per_m = 0.0;
  double preview_angle_rad = 0.0;
  double age_s = 0.0;  // since the last valid frame
};

// What the last frame's search saw, for overlays and tests.
struct LaneDebug {
  cv::Mat view;                            // bird's-eye grey
  cv::Mat binary;                          // 0/1, after the ROI mask
  int first_row = 0;                       // rows above it are cut (kRows)
  std::vector<std::array<int, 2>> masked;  // per row: masked columns [lo, hi)
  std::vector<cv::Rect> windows;
  std::vector<cv::Point2f> left_samples_px;
  std::vector<cv::Point2f> right_samples_px;
  bool from_prior = false;
};

class LaneDetector {
 public:
  LaneDetector(BirdsEyeView view, const LaneDetectorParams& params);

  const BirdsEyeView& view() const { return view_; }
  const LaneDetectorParams& params() const { return params_; }

  // One camera frame (grey or BGR, at the calibration's size) taken at `stamp_s`, with the
  // preceding trailer if the lidar sees one.
  const LaneDetection& Process(const cv::Mat& frame, double stamp_s,
                               const std::optional<Occluder>& occluder);
  const LaneDetection& last() const { return detection_; }
  // Forgets the previous fits and the filter (a camera restart, a jump in the scene).
  void Reset();
  const LaneDebug& debug() const { return debug_; }
  // The widest vectors the warp and the binarisation may use where the CPU has them (the
  // default: the widest it has), or none: cv::remap and the loops as built for the baseline,
  // for benchmarks of the portable path.
  void AllowVectors(VectorWidth widest);

 private:
  struct Sample {
    float row;
    float column;
    float weight;
  };
  void Binarise(const cv::Mat& frame);
  void MaskOccluder(const std::optional<Occluder>& occluder);
  std::optional<int> FindBase(bool left);
  void SlidingWindows(int base_column, std::vector<Sample>& samples);
  void AroundPrior(const LanePolynomial& prior, std::vector<Sample>& samples,
                   double margin_m) const;
  LaneLine Fit(std::vector<Sample>& samples, std::optional<double> prior_c2) const;
  // Whether two lines bound one lane: its width at both ends, and parallel.
  bool Consistent(const LaneLine& left, const LaneLine& right) const;
  // How much a line is to be believed: its span, samples and fit.
  static double Support(const LaneLine& line);
  // The curve `offset_m` to the left of a line (right if negative), measured across it.
  static LanePolynomial OffsetAcross(const LaneLine& line, double offset_m);
  void Evaluate(double stamp_s);

  BirdsEyeView view_;
  LaneDetectorParams params_;
  int box_px_ = 1;
  cv::Mat valid_inner_;  // 0/1: where the adaptive threshold's box sees only valid pixels
  cv::Mat colour_view_;
  // The fused binarisation where it reproduces the OpenCV one below; OpenCV's otherwise.
  std::optional<ViewBinariser> binariser_;
  cv::Mat blurred_;
  cv::Mat mean_;
  cv::Mat diff_;
  std::vector<std::int32_t> histogram_;  // FindBase's column counts
  std::vector<Sample> left_samples_;
  std::vector<Sample> right_samples_;
  std::vector<Sample> window_;
  mutable std::vector<double> fit_x_;
  mutable std::vector<double> fit_y_;
  mutable std::vector<double> fit_weight_;
  mutable std::vector<char> fit_keep_;
  LaneDetection detection_;
  LaneDebug debug_;
  std::optional<double> last_valid_s_;
};

}  // namespace cyclops::perception
