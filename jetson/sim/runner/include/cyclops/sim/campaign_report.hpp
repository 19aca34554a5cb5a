#pragma once

// The report of a checked sweep (a fault campaign): a table per fault kind (runs, failures,
// departures, collisions, the smallest gap and the widest stop in its lane, failures by speed)
// and the failed runs one by one, as Markdown; and a map of the track with every run's onset,
// the failed ones marked, as PNG. Built from the merged table's rows, so that it can be made
// again from a sweep's directory after its runs finished elsewhere (a cluster).

#include <string>
#include <vector>

#include "cyclops/common/status.hpp"
#include "cyclops/sim/sweep.hpp"

namespace cyclops::sim {

struct CampaignSummary {
  std::size_t runs = 0;
  std::size_t failed = 0;
};

// `header` and `rows` as Sweep::TableHeader and TableRow wrote them (the sweep has checks).
// Writes DIR/report.md and DIR/failures.png.
Result<CampaignSummary> WriteCampaignReport(const Sweep& sweep, const std::string& header,
                                            const std::vector<std::string>& rows,
                                            const std::string& dir);

}  // namespace cyclops::sim
