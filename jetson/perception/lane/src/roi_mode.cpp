#include "cyclops/perception/roi_mode.hpp"

#include <array>
#include <string>

namespace cyclops::perception {
namespace {

constexpr std::array kModes = {RoiMode::kStatic, RoiMode::kRows, RoiMode::kWedge};

}  // namespace

const char* ToString(RoiMode mode) {
  switch (mode) {
    case RoiMode::kStatic:
      return "static";
    case RoiMode::kRows:
      return "rows";
    case RoiMode::kWedge:
      return "wedge";
  }
  return "unknown";
}

Result<RoiMode> ParseRoiMode(std::string_view name) {
  for (const RoiMode mode : kModes) {
    if (name == ToString(mode)) {
      return mode;
    }
  }
  return Status(StatusCode::kInvalidArgument,
                "'" + std::string(name) + "' is not static, rows or wedge");
}

}  // namespace cyclops::perception
