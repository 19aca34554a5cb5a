#include "sweep_command.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "cyclops/sim/campaign_report.hpp"
#include "cyclops/sim/report.hpp"
#include "cyclops/sim/runner.hpp"
#include "cyclops/sim/sweep.hpp"

namespace cyclops::tools {
namespace {

namespace fs = std::filesystem;
using sim::Sweep;

// Writes a whole file, or says why it could not.
Status WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  return out ? Status::Ok() : Status(StatusCode::kUnavailable, path + ": cannot write the file");
}

std::string RunDir(const std::string& out, std::size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "runs/%06zu", k);
  return (fs::path(out) / name).string();
}

// One point: its summary.json and its row of the table, in its own directory.
Status RunPoint(const Sweep& sweep, std::size_t k, const std::string& out) {
  Result<sim::Scenario> scenario = sweep.ScenarioAt(k);
  if (!scenario.ok()) {
    return scenario.status();
  }
  Result<sim::RunRecord> run = sim::RunScenario(*scenario);
  if (!run.ok()) {
    return run.status();
  }
  const std::string dir = RunDir(out, k);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    return Status(StatusCode::kUnavailable, dir + ": " + ec.message());
  }
  if (Status s = sim::WriteSummary(*run, dir + "/summary.json"); !s.ok()) {
    return s;
  }
  return WriteText(dir + "/row.csv", sweep.TableRow(k, *run) + "\n");
}

// The points a command covers: every one, or the sample.
std::vector<std::size_t> Points(const Sweep& sweep, const SweepOptions& o) {
  if (o.sample) {
    return sweep.Sample(*o.sample);
  }
  std::vector<std::size_t> all(sweep.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    all[k] = k;
  }
  return all;
}

int Merge(const Sweep& sweep, const std::vector<std::size_t>& points, const std::string& out) {
  const std::string header = sweep.TableHeader();
  std::string table = header + "\n";
  std::vector<std::string> rows;
  std::size_t missing = 0;
  for (const std::size_t k : points) {
    std::ifstream in(RunDir(out, k) + "/row.csv");
    std::string row;
    if (!std::getline(in, row)) {
      ++missing;
      continue;
    }
    table += row + "\n";
    rows.push_back(row);
  }
  const std::string path = (fs::path(out) / "sweep.csv").string();
  if (const Status s = WriteText(path, table); !s.ok()) {
    std::fprintf(stderr, "cyclops-sim: %s\n", s.message().c_str());
    return 1;
  }
  std::printf("%s: %zu of %zu runs%s\n", path.c_str(), points.size() - missing, points.size(),
              missing == 0 ? "" : " (the others have not finished or failed)");
  int status = missing == 0 ? 0 : 1;
  if (sweep.checks) {
    const Result<sim::CampaignSummary> report = sim::WriteCampaignReport(sweep, header, rows, out);
    if (!report.ok()) {
      std::fprintf(stderr, "cyclops-sim: %s\n", report.status().message().c_str());
      return 1;
    }
    std::printf("%s/report.md: %zu runs checked, %zu failed (map: %s/failures.png)\n", out.c_str(),
                report->runs, report->failed, out.c_str());
    if (report->failed > 0) {
      status = 1;
    }
  }
  return status;
}

int Emit(const Sweep& sweep, const SweepOptions& o) {
  const std::string run_one = o.self + " sweep " + o.sweep_file + " --out " + o.out_dir + " --only";
  const std::vector<std::size_t> points = Points(sweep, o);
  const std::string merge = o.self + " sweep " + o.sweep_file + " --out " + o.out_dir +
                            (o.sample ? " --sample " + std::to_string(*o.sample) : "") + " --merge";
  if (o.emit == "parallel") {
    // One command per line: `parallel --sshlogin HOSTS < jobs.txt`, then the merge.
    for (const std::size_t k : points) {
      std::printf("%s %zu\n", run_one.c_str(), k);
    }
    return 0;
  }
  std::string array;
  if (o.sample) {
    for (const std::size_t k : points) {
      array += (array.empty() ? "" : ",") + std::to_string(k);
    }
  } else {
    array = "0-" + std::to_string(sweep.size() - 1);
  }
  std::printf(
      "#!/bin/bash\n"
      "# sbatch this; when every task has finished: %s\n"
      "#SBATCH --job-name=cyclops-sweep\n"
      "#SBATCH --array=%s\n"
      "#SBATCH --cpus-per-task=1\n"
      "%s \"$SLURM_ARRAY_TASK_ID\"\n",
      merge.c_str(), array.c_str(), run_one.c_str());
  return 0;
}

}  // namespace

int SweepCommand(const SweepOptions& o) {
  Result<Sweep> sweep = Sweep::Load(o.sweep_file);
  if (!sweep.ok()) {
    std::fprintf(stderr, "cyclops-sim: %s\n", sweep.status().message().c_str());
    return 2;
  }
  if (!o.emit.empty()) {
    return Emit(*sweep, o);
  }
  if (o.merge) {
    return Merge(*sweep, Points(*sweep, o), o.out_dir);
  }
  if (o.only) {
    if (*o.only >= sweep->size()) {
      std::fprintf(stderr, "cyclops-sim: --only %zu: the sweep has runs 0 to %zu\n", *o.only,
                   sweep->size() - 1);
      return 2;
    }
    const Status s = RunPoint(*sweep, *o.only, o.out_dir);
    if (!s.ok()) {
      std::fprintf(stderr, "cyclops-sim: run %zu: %s\n", *o.only, s.message().c_str());
      return 1;
    }
    return 0;
  }
  // Every point on the local cores: the runs are independent and each is deterministic, so
  // the order they finish in changes nothing.
  const unsigned jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  const std::vector<std::size_t> points = Points(*sweep, o);
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex console;
  std::vector<std::thread> workers;
  int failures = 0;
  const bool terminal = isatty(fileno(stderr)) != 0;
  for (unsigned w = 0; w < jobs; ++w) {
    workers.emplace_back([&] {
      for (std::size_t p = next++; p < points.size(); p = next++) {
        const std::size_t k = points[p];
        const Status s = RunPoint(*sweep, k, o.out_dir);
        const std::lock_guard<std::mutex> lock(console);
        ++done;
        if (!s.ok()) {
          ++failures;
          std::fprintf(stderr, "cyclops-sim: run %zu: %s\n", k, s.message().c_str());
        }
        if (terminal) {
          std::fprintf(stderr, "\rsweep: %zu/%zu runs", done.load(), points.size());
        } else if (done * 10 / points.size() != (done - 1) * 10 / points.size()) {
          std::fprintf(stderr, "sweep: %zu/%zu runs\n", done.load(), points.size());
        }
      }
    });
  }
  for (std::thread& t : workers) {
    t.join();
  }
  if (terminal) {
    std::fprintf(stderr, "\n");
  }
  const int merged = Merge(*sweep, points, o.out_dir);
  return failures > 0 ? 1 : merged;
}

}  // namespace cyclops::tools
