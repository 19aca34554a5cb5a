// The lane detector's parameter table: every numeric key of its section, with unit and range.

#include <ostream>
#include <string>

#include "cyclops/common/param_spec.hpp"
#include "cyclops/perception/lane_detector.hpp"

namespace cyclops::perception {
namespace {

using P = LaneDetectorParams;

std::optional<ParamError> Relations(const P& p) {
  if (p.blur_kernel_px % 2 == 0) {
    return ParamError{"blur_kernel_px", "must be odd"};
  }
  if (p.base_inner >= p.base_outer) {
    return ParamError{"base_inner", "must be below base_outer"};
  }
  if (p.min_span_m > p.curve_span_m) {
    return ParamError{"min_span_m", "must not exceed curve_span_m"};
  }
  return std::nullopt;
}

const ParamSpec<P> kRows[] = {
    {"lane_width_m", [](P& p) -> double& { return p.lane_width_m; }, "m", 0.05, 10.0,
     "centre-to-centre distance of the lane's two lines"},
    {"line_width_m", [](P& p) -> double& { return p.line_width_m; }, "m", 0.001, 1.0,
     "a painted line's width"},
    {"blur_kernel_px", [](P& p) -> int& { return p.blur_kernel_px; }, "px", 1.0, 31.0,
     "Gaussian blur kernel, odd; 1 for none"},
    {"global_threshold_dn", [](P& p) -> double& { return p.global_threshold_dn; }, "DN", 0.0, 255.0,
     "global binarisation: the level"},
    {"adaptive_box_m", [](P& p) -> double& { return p.adaptive_box_m; }, "m", 0.001, 10.0,
     "adaptive binarisation: the box the local mean is taken over"},
    {"adaptive_offset_dn", [](P& p) -> double& { return p.adaptive_offset_dn; }, "DN", 0.0, 255.0,
     "adaptive binarisation: paint exceeds the local mean by this"},
    {"histogram_fraction", [](P& p) -> double& { return p.histogram_fraction; }, "", 0.05, 1.0,
     "bottom fraction of the visible rows searched for the lines' bases"},
    {"base_inner", [](P& p) -> double& { return p.base_inner; }, "lane widths", 0.0, 3.0,
     "a base is looked for from this far to its side of the axis"},
    {"base_outer", [](P& p) -> double& { return p.base_outer; }, "lane widths", 0.0, 3.0,
     "... to this far"},
    {"base_min_fill", [](P& p) -> double& { return p.base_min_fill; }, "", 0.0, 1.0,
     "fraction of the searched rows white in a base's column"},
    {"windows", [](P& p) -> int& { return p.windows; }, "", 1.0, 100.0, "sliding windows"},
    {"window_margin_m", [](P& p) -> double& { return p.window_margin_m; }, "m", 0.001, 10.0,
     "a window's half width"},
    {"window_min_px", [](P& p) -> int& { return p.window_min_px; }, "px", 1.0, 1e6,
     "white pixels that recentre a window"},
    {"prior_margin_m", [](P& p) -> double& { return p.prior_margin_m; }, "m", 0.001, 10.0,
     "half width of the search around the previous frame's fit"},
    {"min_samples", [](P& p) -> int& { return p.min_samples; }, "", 3.0, 1e5,
     "sample rows a line needs"},
    {"min_span_m", [](P& p) -> double& { return p.min_span_m; }, "m", 0.0, 100.0,
     "floor a line's samples must span"},
    {"curve_span_m", [](P& p) -> double& { return p.curve_span_m; }, "m", 0.0, 100.0,
     "shorter spans fit a straight line"},
    {"outlier_m", [](P& p) -> double& { return p.outlier_m; }, "m", 0.0001, 10.0,
     "samples farther from the fit are dropped"},
    {"curvature_prior_weight", [](P& p) -> double& { return p.curvature_prior_weight; }, "px m^4",
     0.0, 1e6, "weight of the earlier frames' curvature in a short line's fit"},
    {"width_tolerance", [](P& p) -> double& { return p.width_tolerance; }, "", 0.0, 1.0,
     "lane width error allowed at the near and far ends, of lane_width_m"},
    {"parallel_tolerance", [](P& p) -> double& { return p.parallel_tolerance; }, "", 0.0, 1.0,
     "width change allowed along the span, of lane_width_m"},
    {"max_curvature_per_m", [](P& p) -> double& { return p.max_curvature_per_m; }, "1/m", 0.0,
     100.0, "sharper fits are refused"},
    {"max_residual_m", [](P& p) -> double& { return p.max_residual_m; }, "m", 0.0001, 10.0,
     "worse fits are refused"},
    {"preview_m", [](P& p) -> double& { return p.preview_m; }, "m", 0.0, 200.0,
     "the preview point, ahead of the rear axle"},
    {"smoothing", [](P& p) -> double& { return p.smoothing; }, "", 0.01, 1.0,
     "weight of a new measurement in the filtered outputs"},
    {"lost_after_s", [](P& p) -> double& { return p.lost_after_s; }, "s", 0.0, 60.0,
     "no valid frame for this long: the lane is lost"},
    {"roi_margin_m", [](P& p) -> double& { return p.roi_margin_m; }, "m", 0.0, 10.0,
     "kept clear around the trailer's face and wedge"},
};

const ParamNote kNotes[] = {
    {"colour_weights_bgr", "3 numbers (blue, green, red)", "[0.114, 0.587, 0.299]",
     "weights that turn a colour frame grey"},
    {"binarisation", "global, adaptive", "adaptive", "how paint is told from floor"},
    {"roi_mode", "static, rows, wedge", "wedge",
     "what the preceding trailer masks: nothing, the rows beyond it, or its wedge"},
};

const ParamTable<P> kTable{"lane_detector", kRows, Relations, kNotes};

}  // namespace

const ParamTable<LaneDetectorParams>& LaneDetectorParamTable() {
  return kTable;
}

Status LaneDetectorParams::Validate() const {
  return ValidateParams(*this, kTable);
}

void WriteLaneDetectorParamsYaml(std::ostream& out, const LaneDetectorParams& params, int indent) {
  WriteParamsYaml(out, kTable, params, indent);
  const ParamSpec<double> weight{"", [](double& w) -> double& { return w; }, "", 0.0, 0.0, ""};
  std::string weights = "[";
  for (std::size_t i = 0; i < params.colour_weights_bgr.size(); ++i) {
    weights += (i == 0 ? "" : ", ") + ParamYamlValue(weight, params.colour_weights_bgr[i]);
  }
  weights += "]";
  WriteYamlLine(out, indent, "colour_weights_bgr", weights);
  WriteYamlLine(out, indent, "binarisation",
                params.binarisation == Binarisation::kGlobal ? "global" : "adaptive");
  WriteYamlLine(out, indent, "roi_mode", ToString(params.roi_mode));
}

}  // namespace cyclops::perception
