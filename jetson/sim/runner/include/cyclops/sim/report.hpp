#pragma once

// A run's outputs: one CSV per truck, summary.json, and PNG figures like the paper's (speed,
// gap and lateral error against time, the leader's curve segments shaded).

#include <string>

#include "cyclops/common/status.hpp"
#include "cyclops/sim/run_record.hpp"

namespace cyclops::sim {

// `<dir>/<truck>.csv`: fixed columns and precision, so that a seed reproduces it byte for byte.
Status WriteCsv(const RunRecord& record, const std::string& dir);
// The summary's text (JSON).
std::string SummaryJson(const RunRecord& record);
Status WriteSummary(const RunRecord& record, const std::string& path);
// `<dir>/speed.png`, `gap.png`, `lateral_error.png`.
Status WriteFigures(const RunRecord& record, const std::string& dir);

}  // namespace cyclops::sim
