#include "cyclops/common/camera_config.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <vector>

namespace cyclops {
namespace {

std::string Shortest(double value) {
  // Shortest round-trip form (to_chars), so a written calibration reads back bit for bit.
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::to_string(value);
}

// A whole number of pixels in [1, 100000], read through the reader's number check; optional
// (keeping `fallback`) when a preset supplies it.
int ReadSize(ConfigReader& reader, const std::string& key, std::optional<int> fallback) {
  if (fallback && !reader.Has(key)) {
    return *fallback;
  }
  const double v = reader.Number(key, 1.0, 100000.0);
  if (reader.ok() && v != std::floor(v)) {
    reader.Fail(key, "expected a whole number of pixels");
  }
  return static_cast<int>(v);
}

double ReadNumber(ConfigReader& reader, const std::string& key, std::optional<double> fallback,
                  double min, double max) {
  return fallback ? reader.NumberOr(key, *fallback, min, max) : reader.Number(key, min, max);
}

std::optional<CameraIntrinsics> Preset(const std::string& name) {
  if (name == "wide_lens") {
    return CameraIntrinsics::WideLens();
  }
  const char* const kOriginal[] = {"original_lv", "original_fv1", "original_fv2"};
  for (int i = 0; i < 3; ++i) {
    if (name == kOriginal[i]) {
      return CameraIntrinsics::OriginalTruck(i);
    }
  }
  return std::nullopt;
}

}  // namespace

const char* ToString(LensModel model) {
  return model == LensModel::kBrown ? "brown" : "kannala_brandt";
}

Result<CameraIntrinsics> ParseCameraIntrinsics(const ConfigNode& node) {
  ConfigReader r(node);
  std::optional<CameraIntrinsics> preset;
  if (const auto name = r.OptionalString("preset")) {
    preset = Preset(*name);
    if (!preset) {
      r.Fail("preset",
             "\"" + *name + "\" is not one of wide_lens, original_lv, original_fv1, original_fv2");
    }
  }
  const auto from = [&](auto member) {
    return preset ? std::optional<double>((*preset).*member) : std::nullopt;
  };
  CameraIntrinsics in = preset.value_or(CameraIntrinsics{});
  in.width_px =
      ReadSize(r, "width_px", preset ? std::optional<int>(preset->width_px) : std::nullopt);
  in.height_px =
      ReadSize(r, "height_px", preset ? std::optional<int>(preset->height_px) : std::nullopt);
  in.fx_px = ReadNumber(r, "fx_px", from(&CameraIntrinsics::fx_px), 1e-3, 1e6);
  in.fy_px = ReadNumber(r, "fy_px", from(&CameraIntrinsics::fy_px), 1e-3, 1e6);
  in.cx_px = ReadNumber(r, "cx_px", from(&CameraIntrinsics::cx_px), 0.0, in.width_px);
  in.cy_px = ReadNumber(r, "cy_px", from(&CameraIntrinsics::cy_px), 0.0, in.height_px);

  if (!preset || r.Has("model")) {
    const std::string model = r.String("model");
    if (model == "brown") {
      in.model = LensModel::kBrown;
    } else if (model == "kannala_brandt") {
      in.model = LensModel::kKannalaBrandt;
    } else if (r.ok()) {
      r.Fail("model", "\"" + model + "\" is not brown or kannala_brandt");
    }
  }

  const std::size_t max_terms = in.model == LensModel::kBrown ? 3 : 4;
  if (!preset || r.Has("k")) {
    const std::vector<ConfigNode> k = r.Sequence("k", true);
    if (r.ok() && (k.empty() || k.size() > max_terms)) {
      r.Fail("k", "expected 1 to " + std::to_string(max_terms) + " terms for " +
                      ToString(in.model) + ", got " + std::to_string(k.size()));
    }
    in.k = {0.0, 0.0, 0.0, 0.0};
    for (std::size_t i = 0; r.ok() && i < k.size(); ++i) {
      double v = 0.0;
      if (!k[i].node().IsScalar() || !YAML::convert<double>::decode(k[i].node(), v) ||
          !std::isfinite(v) || std::fabs(v) > 100.0) {
        r.Fail("k", "term " + std::to_string(i) + " is not a number in [-100, 100]");
      }
      in.k[i] = v;
    }
  }

  in.p1 = r.NumberOr("p1", preset ? in.p1 : 0.0, -1.0, 1.0);
  in.p2 = r.NumberOr("p2", preset ? in.p2 : 0.0, -1.0, 1.0);
  if (r.ok() && in.model == LensModel::kKannalaBrandt && (in.p1 != 0.0 || in.p2 != 0.0)) {
    r.Fail(in.p1 != 0.0 ? "p1" : "p2", "kannala_brandt has no tangential terms; expected 0");
  }
  // Accepted so that a calibration file can be used as it was written.
  (void)r.OptionalNumber("rms_px", 0.0, 1e3);

  if (Status s = r.Finish(); !s.ok()) {
    return s;
  }
  if (Status s = in.Validate(); !s.ok()) {
    return Status(s.code(), node.Where() + ": " + s.message());
  }
  return in;
}

std::string FormatCameraIntrinsics(const CameraIntrinsics& in, std::optional<double> rms_px,
                                   std::string_view comment) {
  std::ostringstream out;
  std::istringstream lines{std::string(comment)};
  for (std::string line; std::getline(lines, line);) {
    out << "# " << line << '\n';
  }
  out << "width_px: " << in.width_px << '\n'
      << "height_px: " << in.height_px << '\n'
      << "fx_px: " << Shortest(in.fx_px) << '\n'
      << "fy_px: " << Shortest(in.fy_px) << '\n'
      << "cx_px: " << Shortest(in.cx_px) << '\n'
      << "cy_px: " << Shortest(in.cy_px) << '\n'
      << "model: " << ToString(in.model) << '\n';
  const std::size_t terms = in.model == LensModel::kBrown ? 3 : 4;
  out << "k: [";
  for (std::size_t i = 0; i < terms; ++i) {
    out << (i == 0 ? "" : ", ") << Shortest(in.k[i]);
  }
  out << "]\n"
      << "p1: " << Shortest(in.p1) << '\n'
      << "p2: " << Shortest(in.p2) << '\n';
  if (rms_px) {
    out << "rms_px: " << Shortest(*rms_px) << '\n';
  }
  return out.str();
}

}  // namespace cyclops
