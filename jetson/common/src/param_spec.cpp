#include "cyclops/common/param_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <ostream>

namespace cyclops {
namespace param_detail {
namespace {

std::string Number(double v, int precision) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", precision, v);
  return buffer;
}

bool Whole(Kind kind) {
  return kind == Kind::kInteger || kind == Kind::kUnsigned;
}

bool MinOpen(ParamBounds b) {
  return b == ParamBounds::kOpenMin || b == ParamBounds::kOpen;
}

bool MaxOpen(ParamBounds b) {
  return b == ParamBounds::kOpenMax || b == ParamBounds::kOpen;
}

}  // namespace

std::optional<double> ReadSi(ConfigReader& r, const RowInfo& info) {
  constexpr double kAny = std::numeric_limits<double>::max();
  const std::optional<double> yaml = r.OptionalNumber(info.key, -kAny, kAny);
  if (!yaml) {
    return std::nullopt;
  }
  if (Whole(info.kind) && *yaml != std::floor(*yaml)) {
    r.Fail(info.key, Number(*yaml, 17) + " is not a whole number");
    return std::nullopt;
  }
  const double si = *yaml * info.scale;
  if (std::string reason = RangeReason(info, si); !reason.empty()) {
    r.Fail(info.key, reason);
    return std::nullopt;
  }
  return si;
}

std::string RangeReason(const RowInfo& info, double si) {
  const double lo = info.min * info.scale;
  const double hi = info.max * info.scale;
  const bool above = MinOpen(info.bounds) ? si > lo : si >= lo;
  const bool below = MaxOpen(info.bounds) ? si < hi : si <= hi;
  if (above && below) {
    return "";
  }
  std::string reason = Number(si / info.scale, 6);
  reason += " is out of range ";
  reason += MinOpen(info.bounds) ? "(" : "[";
  reason += Number(info.min, 6);
  reason += ", ";
  reason += Number(info.max, 6);
  reason += MaxOpen(info.bounds) ? ")" : "]";
  if (*info.unit != '\0') {
    reason += " ";
    reason += info.unit;
  }
  return reason;
}

std::string FormatYaml(const RowInfo& info, double si, bool (*holds)(const void*, double),
                       const void* context) {
  const double yaml = si / info.scale;
  if (Whole(info.kind)) {
    return Number(yaml, 17);
  }
  // The shortest text that reads back as the same value: 30 rather than 29.999999999999996
  // for a default written as 30 degrees in radians.
  // From the integer part's digits up, so that %g never turns 30 into 3e+01.
  const double magnitude = std::fabs(yaml);
  const int digits = magnitude >= 1.0 ? static_cast<int>(std::floor(std::log10(magnitude))) + 1 : 1;
  for (int precision = std::min(digits, 17); precision <= 17; ++precision) {
    std::string text = Number(yaml, precision);
    if (holds(context, std::strtod(text.c_str(), nullptr) * info.scale)) {
      return text;
    }
  }
  return Number(yaml, 17);
}

std::string FormatBound(const RowInfo& info, bool upper) {
  if (info.kind == Kind::kBool) {
    return "";
  }
  const bool open = upper ? MaxOpen(info.bounds) : MinOpen(info.bounds);
  std::string value = Number(upper ? info.max : info.min, 6);
  if (!open) {
    return value;
  }
  return (upper ? "< " : "> ") + value;
}

void WriteMarkdownHeader(std::ostream& out) {
  out << "| key | unit | default | min | max | description |\n"
      << "|---|---|---|---|---|---|\n";
}

void WriteMarkdownRow(std::ostream& out, const RowInfo& info, const std::string& default_text,
                      const char* description) {
  out << "| `" << info.key << "` | " << info.unit << " | " << default_text << " | "
      << FormatBound(info, false) << " | " << FormatBound(info, true) << " | " << description
      << " |\n";
}

void WriteMarkdownNote(std::ostream& out, const ParamNote& note) {
  out << "| `" << note.key << "` | | " << note.default_value << " | one of: " << note.values
      << " | | " << note.description << " |\n";
}

}  // namespace param_detail

void WriteYamlLine(std::ostream& out, int indent, const std::string& key, const std::string& value,
                   const std::string& comment) {
  out << std::string(static_cast<std::size_t>(indent), ' ') << key << ": " << value;
  if (!comment.empty()) {
    out << "  # " << comment;
  }
  out << '\n';
}

}  // namespace cyclops
