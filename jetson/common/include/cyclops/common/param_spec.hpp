#pragma once

// Parameter spec tables: one row per tunable field of a parameter struct (its YAML key, the
// member, unit, range and a line of description), from which parsing, validation, the YAML
// of the values in force and docs/params.md all come, so a range or a key is written once.
// The default is the default-constructed struct's member initialiser; the table never repeats
// it.
//
//   const ParamSpec<GapParams> kRows[] = {
//       {"kp_per_s", [](GapParams& p) -> double& { return p.kp_per_s; }, "1/s", 0.0, 10.0,
//        "K_GP: reference per metre of gap error"},
//   };
//   const ParamTable<GapParams> kTable{"gap_controller", kRows};
//   Result<GapParams> p = ParseParams(node, kTable, GapParams{});
//   Status s = ValidateParams(*p, kTable);
//
// A YAML value times `scale` is the SI value held in the struct (degrees in YAML for radians
// inside: scale pi/180). Ranges are in YAML units and checked on the SI value, the same test
// for a parsed file and for a struct built in code.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "cyclops/common/config.hpp"
#include "cyclops/common/status.hpp"

namespace cyclops {

inline constexpr double kParamDegToRad = 0.017453292519943295;  // pi / 180

// Which ends of [min, max] are themselves out of range.
enum class ParamBounds { kClosed, kOpenMin, kOpenMax, kOpen };

// The member a row reads and writes: a capture-less lambda converts to one of these, which
// reaches nested members (`p.mount_offset.x_m`) as easily as direct ones.
template <class P>
using ParamMember =
    std::variant<double& (*)(P&), int& (*)(P&), std::uint32_t& (*)(P&), std::size_t& (*)(P&),
                 bool& (*)(P&), std::chrono::nanoseconds& (*)(P&),
                 std::chrono::milliseconds& (*)(P&)>;

template <class P>
struct ParamSpec {
  const char* key = "";
  ParamMember<P> member;
  const char* unit = "";  // of the YAML value; "" for counts, ratios and switches
  double min = 0.0;       // in YAML units (ignored for a bool)
  double max = 0.0;
  const char* description = "";
  double scale = 1.0;  // SI value = YAML value * scale
  ParamBounds bounds = ParamBounds::kClosed;
};

// A key read by hand beside the table (an enum's name, a list), for the docs only.
struct ParamNote {
  const char* key;
  const char* values;  // what it may be, in words ("wedge, rows or static")
  const char* default_value;
  const char* description;
};

// Why a value is refused, and which key to name.
struct ParamError {
  std::string key;
  std::string reason;
};

template <class P>
struct ParamTable {
  const char* section = "";  // the YAML section under `params:`, and the prefix Validate names
  std::span<const ParamSpec<P>> rows;
  // Relations between fields a range cannot state (one bound at least another field); null
  // when there are none. Run by ParseParams and ValidateParams alike.
  std::optional<ParamError> (*relations)(const P&) = nullptr;
  std::span<const ParamNote> notes = {};
};

namespace param_detail {

// The row with its member's type erased: what the non-template code needs to know.
enum class Kind { kReal, kInteger, kUnsigned, kBool, kDuration };
struct RowInfo {
  const char* key;
  const char* unit;
  double min;
  double max;
  double scale;
  ParamBounds bounds;
  Kind kind;
};

// Reads `info.key` if present: its SI value, range-checked (failures recorded in `r`).
std::optional<double> ReadSi(ConfigReader& r, const RowInfo& info);
// Empty if `si` is within the row's range, else the reason.
std::string RangeReason(const RowInfo& info, double si);
// The YAML text of `si`: the shortest that `holds` accepts as reading back the same value.
std::string FormatYaml(const RowInfo& info, double si, bool (*holds)(const void*, double),
                       const void* context);
std::string FormatBound(const RowInfo& info, bool upper);
void WriteMarkdownHeader(std::ostream& out);
void WriteMarkdownRow(std::ostream& out, const RowInfo& info, const std::string& default_text,
                      const char* description);
void WriteMarkdownNote(std::ostream& out, const ParamNote& note);

template <class T>
constexpr Kind KindOf() {
  if constexpr (std::is_same_v<T, double>) {
    return Kind::kReal;
  } else if constexpr (std::is_same_v<T, int>) {
    return Kind::kInteger;
  } else if constexpr (std::is_same_v<T, bool>) {
    return Kind::kBool;
  } else if constexpr (std::is_integral_v<T>) {
    return Kind::kUnsigned;
  } else {
    return Kind::kDuration;
  }
}

template <class T>
double ToSi(const T& value) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(value);
  } else {
    return std::chrono::duration<double>(value).count();
  }
}

template <class T>
void FromSi(double si, T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    value = si != 0.0;
  } else if constexpr (std::is_arithmetic_v<T>) {
    value = static_cast<T>(si);  // ReadSi checked the range and that it is whole
  } else {
    value = std::chrono::round<T>(std::chrono::duration<double>(si));
  }
}

template <class P>
RowInfo Info(const ParamSpec<P>& row) {
  const Kind kind = std::visit(
      [](auto get) {
        using T = std::remove_reference_t<decltype(get(std::declval<P&>()))>;
        return KindOf<T>();
      },
      row.member);
  return {row.key, row.unit, row.min, row.max, row.scale, row.bounds, kind};
}

template <class P>
double GetSi(const ParamSpec<P>& row, P& params) {
  return std::visit([&params](auto get) { return ToSi(get(params)); }, row.member);
}

template <class P>
void SetSi(const ParamSpec<P>& row, P& params, double si) {
  std::visit([&params, si](auto get) { FromSi(si, get(params)); }, row.member);
}

}  // namespace param_detail

// Reads the table's keys present in `r`'s mapping into `params` (others keep their values),
// recording the first bad value in `r`. For structs with hand-read keys too: read those from
// the same reader, then Finish it and CheckRelations.
template <class P>
void ReadParams(ConfigReader& r, const ParamTable<P>& table, P& params) {
  for (const ParamSpec<P>& row : table.rows) {
    const param_detail::RowInfo info = param_detail::Info(row);
    if (info.kind == param_detail::Kind::kBool) {
      bool& value = std::get<bool& (*)(P&)>(row.member)(params);
      value = r.BoolOr(row.key, value);
    } else if (const std::optional<double> si = param_detail::ReadSi(r, info)) {
      param_detail::SetSi(row, params, *si);
    }
  }
}

// The table's relations, recorded in `r` against the key they name.
template <class P>
void CheckRelations(ConfigReader& r, const ParamTable<P>& table, const P& params) {
  if (table.relations == nullptr || !r.ok()) {
    return;
  }
  if (const std::optional<ParamError> e = table.relations(params)) {
    r.Fail(e->key, e->reason);
  }
}

// A mapping of the table's keys over `defaults`: missing keys keep those, unknown keys and bad
// values are refused with the file, the key and the reason.
template <class P>
Result<P> ParseParams(const ConfigNode& node, const ParamTable<P>& table, const P& defaults) {
  P params = defaults;
  ConfigReader r(node);
  ReadParams(r, table, params);
  CheckRelations(r, table, params);
  if (Status s = r.Finish(); !s.ok()) {
    return s;
  }
  return params;
}

// Every row's value in range and the relations kept; the message names `section.key`.
template <class P>
Status ValidateParams(const P& params, const ParamTable<P>& table) {
  P copy = params;  // the accessors take a mutable struct
  for (const ParamSpec<P>& row : table.rows) {
    const param_detail::RowInfo info = param_detail::Info(row);
    if (info.kind == param_detail::Kind::kBool) {
      continue;
    }
    const std::string reason = param_detail::RangeReason(info, param_detail::GetSi(row, copy));
    if (!reason.empty()) {
      return Status(StatusCode::kInvalidArgument,
                    std::string(table.section) + "." + row.key + ": " + reason);
    }
  }
  if (table.relations != nullptr) {
    if (const std::optional<ParamError> e = table.relations(params)) {
      return Status(StatusCode::kInvalidArgument,
                    std::string(table.section) + "." + e->key + ": " + e->reason);
    }
  }
  return Status::Ok();
}

// The YAML text of one row's value in `params`, which reads back as the same value.
template <class P>
std::string ParamYamlValue(const ParamSpec<P>& row, const P& params) {
  const param_detail::RowInfo info = param_detail::Info(row);
  P copy = params;
  const double si = param_detail::GetSi(row, copy);
  if (info.kind == param_detail::Kind::kBool) {
    return si != 0.0 ? "true" : "false";
  }
  struct Context {
    const ParamSpec<P>* row;
    P* probe;
    double si;
  };
  P probe = params;
  const Context context{&row, &probe, si};
  const auto holds = [](const void* c, double candidate_si) {
    const auto* ctx = static_cast<const Context*>(c);
    param_detail::SetSi(*ctx->row, *ctx->probe, candidate_si);
    return param_detail::GetSi(*ctx->row, *ctx->probe) == ctx->si;
  };
  return param_detail::FormatYaml(info, si, holds, &context);
}

// The table as markdown: key, unit, default, min, max, description; the notes after.
template <class P>
void WriteParamsMarkdown(std::ostream& out, const ParamTable<P>& table) {
  param_detail::WriteMarkdownHeader(out);
  const P defaults{};
  for (const ParamSpec<P>& row : table.rows) {
    param_detail::WriteMarkdownRow(out, param_detail::Info(row), ParamYamlValue(row, defaults),
                                   row.description);
  }
  for (const ParamNote& note : table.notes) {
    param_detail::WriteMarkdownNote(out, note);
  }
}

// `key: value` at `indent` spaces, with a trailing comment if `comment` is not empty.
void WriteYamlLine(std::ostream& out, int indent, const std::string& key, const std::string& value,
                   const std::string& comment = "");

// One `key: value  # unit` line per row, indented by `indent` spaces: the values in force,
// loadable back through ParseParams.
template <class P>
void WriteParamsYaml(std::ostream& out, const ParamTable<P>& table, const P& params, int indent) {
  for (const ParamSpec<P>& row : table.rows) {
    WriteYamlLine(out, indent, row.key, ParamYamlValue(row, params), row.unit);
  }
}

}  // namespace cyclops
