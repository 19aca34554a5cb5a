#pragma once

// `cyclops-sim sweep`: every point of a sweep on the local cores (or a spread sample of them,
// --sample), one point (--only, for a cluster's job), the merge of finished points into one
// table, or the job list for GNU parallel or a Slurm array. A sweep with checks (a fault
// campaign) also gets its report (report.md, failures.png) and fails when a run fails them.

#include <optional>
#include <string>

namespace cyclops::tools {

struct SweepOptions {
  std::string sweep_file;
  std::string out_dir;
  unsigned jobs = 0;  // 0: every core
  std::optional<std::size_t> only;
  std::optional<std::size_t> sample;  // run (and merge) only this many points, spread out
  bool merge = false;
  std::string emit;  // "", "parallel" or "slurm"
  std::string self;  // this program's path, for the emitted commands
};

int SweepCommand(const SweepOptions& options);

}  // namespace cyclops::tools
