// cyclops-sim: the proving-ground simulator. `run` plays a scenario in lock step (every
// truck's real firmware core and truck stack) and writes its report; `list` shows the
// scenarios shipped with Cyclops; `replay` replays a truck's recording (`run --record`) and
// checks that it reproduces every output bit for bit; `serve` plays a scenario in real time with
// each truck's program a cyclops-truck process of its own (served_platoon.hpp).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "cyclops/sim/replay_recording.hpp"
#include "cyclops/sim/report.hpp"
#include "cyclops/sim/runner.hpp"
#include "cyclops/sim/scenario.hpp"
#include "live_platoon.hpp"
#include "progress.hpp"
#include "run_viewers.hpp"
#include "served_platoon.hpp"
#include "sweep_command.hpp"

namespace {

using cyclops::sim::RunRecord;
using cyclops::sim::Scenario;

std::string DefaultScenarioDir() {
  const char* env = std::getenv("CYCLOPS_SCENARIO_DIR");
  return env != nullptr ? env : CYCLOPS_SCENARIO_DIR;
}

void PrintReport(const RunRecord& r, const std::string& out_dir) {
  std::printf("\nscenario %s, seed %llu: %.1f s simulated in %.2f s (%.1fx real time)\n",
              r.scenario.c_str(), static_cast<unsigned long long>(r.seed), r.sim_time_s,
              r.wall_time_s, r.real_time_factor());
  std::printf("%-6s %12s %12s %12s %12s %10s %10s %10s %6s\n", "truck", "lat_rms_cm", "lat_max_cm",
              "gap_rms_cm", "gap_max_cm", "min_gap_m", "departures", "collisions", "modes");
  for (std::size_t i = 0; i < r.trucks.size(); ++i) {
    const auto& m = r.trucks[i];
    if (i == 0) {
      std::printf("%-6s %12.2f %12.2f %12s %12s %10s %10zu %10zu %6zu\n", m.name.c_str(),
                  100 * m.lateral_error_rms_m, 100 * m.lateral_error_max_m, "-", "-", "-",
                  m.lane_departures_s.size(), m.collisions_s.size(), m.mode_changes.size());
    } else {
      std::printf("%-6s %12.2f %12.2f %12.2f %12.2f %10.3f %10zu %10zu %6zu\n", m.name.c_str(),
                  100 * m.lateral_error_rms_m, 100 * m.lateral_error_max_m, 100 * m.gap_error_rms_m,
                  100 * m.gap_error_max_m, m.min_gap_m, m.lane_departures_s.size(),
                  m.collisions_s.size(), m.mode_changes.size());
    }
  }
  for (std::size_t i = 0; i < r.string_stability_ratios.size(); ++i) {
    std::printf(
        "string stability %s/%s (peak gap error in the leader's manoeuvres): %.3f; whole run: "
        "%.3f\n",
        r.trucks[i + 2].name.c_str(), r.trucks[i + 1].name.c_str(), r.string_stability_ratios[i],
        r.peak_gap_error_ratios[i]);
  }
  if (r.v2v_sent > 0) {  // a served run's trucks talk over the real network, not the model
    std::printf("V2V: %llu sent, %llu lost\n", static_cast<unsigned long long>(r.v2v_sent),
                static_cast<unsigned long long>(r.v2v_lost));
  }
  if (!out_dir.empty()) {
    std::printf("outputs in %s\n", out_dir.c_str());
  }
}

bool WriteOutputs(const Scenario& scenario, const RunRecord& run, const std::string& out_dir) {
  if (out_dir.empty()) {
    return true;
  }
  for (const cyclops::Status& s :
       {scenario.write_csv ? cyclops::sim::WriteCsv(run, out_dir) : cyclops::Status::Ok(),
        scenario.write_json ? cyclops::sim::WriteSummary(run, out_dir + "/summary.json")
                            : cyclops::Status::Ok(),
        scenario.write_png ? cyclops::sim::WriteFigures(run, out_dir) : cyclops::Status::Ok()}) {
    if (!s.ok()) {
      std::fprintf(stderr, "cyclops-sim: %s\n", s.message().c_str());
      return false;
    }
  }
  return true;
}

// The scenario with the command line's overrides: a seed (empty: the file's) and a duration
// (0: the file's).
cyclops::Result<Scenario> LoadScenario(const std::string& path, const std::string& seed,
                                       double duration_s) {
  cyclops::Result<Scenario> scenario = Scenario::Load(path);
  if (scenario.ok() && !seed.empty()) {
    scenario->seed = std::stoull(seed);
  }
  if (scenario.ok() && duration_s > 0.0) {
    scenario->duration_s = duration_s;
  }
  return scenario;
}

bool MakeDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "cyclops-sim: %s: %s\n", dir.c_str(), ec.message().c_str());
    return false;
  }
  return true;
}

struct RunArgs {
  std::string scenario;
  std::string out_dir;
  std::string seed;
  double duration_s = 0.0;
  bool quiet = false;
  std::string record_dir;
  bool live = false;
  cyclops::comms::platoon::DdsOptions dds;
  std::string credentials;  // with --live: each truck joins the secured platoon as itself
  std::string mcap;         // the run for the viewers, as an MCAP file
  std::string foxglove;     // with --live: HOST:PORT of a live Foxglove server
  cyclops::sim::ViewerOptions viewer;
};

int RunCommand(const RunArgs& a) {
  const std::string& out_dir = a.out_dir;
  const std::string& record_dir = a.record_dir;
  const bool quiet = a.quiet;
  cyclops::Result<Scenario> scenario = LoadScenario(a.scenario, a.seed, a.duration_s);
  if (!scenario.ok()) {
    std::fprintf(stderr, "cyclops-sim: %s\n", scenario.status().message().c_str());
    return 2;
  }
  if (!out_dir.empty() && !MakeDirectory(out_dir)) {
    return 2;
  }
  cyclops::tools::ProgressBar bar(stderr);
  cyclops::sim::RunOptions options;
  options.record_dir = record_dir;
  std::unique_ptr<cyclops::apps::LivePlatoon> live;
  if (a.live) {
    std::vector<std::uint32_t> ids;
    for (const auto& t : scenario->trucks) {
      ids.push_back(t.id);
    }
    auto created = cyclops::apps::LivePlatoon::Create(a.dds, ids, a.credentials);
    if (!created.ok()) {
      std::fprintf(stderr, "cyclops-sim: platoon: %s\n", created.status().message().c_str());
      return 3;
    }
    live = std::move(created).value();
    options.live = live.get();
    std::printf("live on DDS domain %u: the trucks publish, the centre commands\n",
                a.dds.domain_id);
    std::fflush(stdout);
  }
  if (!quiet) {
    options.progress = [&bar](double done, double total) { bar.Update(done, total); };
  }
  std::unique_ptr<cyclops::apps::RunViewers> viewers;
  if (!a.mcap.empty() || !a.foxglove.empty()) {
    auto opened = cyclops::apps::RunViewers::Open(a.mcap, a.foxglove,
                                                  {{"scenario", scenario->name},
                                                   {"file", a.scenario},
                                                   {"seed", std::to_string(scenario->seed)}});
    if (!opened.ok()) {
      std::fprintf(stderr, "cyclops-sim: %s\n", opened.status().message().c_str());
      return 2;
    }
    viewers = std::move(opened).value();
    options.viewer = viewers->sink();
    options.viewer_options = a.viewer;
    if (!a.foxglove.empty()) {
      std::printf("Foxglove live on ws://%s\n", a.foxglove.c_str());
      std::fflush(stdout);
    }
  }
  cyclops::Result<RunRecord> run = cyclops::sim::RunScenario(*scenario, options);
  if (!quiet) {
    bar.Finish();
  }
  if (viewers) {
    if (const cyclops::Status closed = viewers->Close(); !closed.ok()) {
      std::fprintf(stderr, "cyclops-sim: %s\n", closed.message().c_str());
      return 1;
    }
  }
  if (!run.ok()) {
    std::fprintf(stderr, "cyclops-sim: %s\n", run.status().message().c_str());
    return 2;
  }
  if (!WriteOutputs(*scenario, *run, out_dir)) {
    return 1;
  }
  PrintReport(*run, out_dir);
  if (viewers) {
    std::printf("%s\n", viewers->Describe().c_str());
  }
  if (!record_dir.empty()) {
    std::printf("recordings in %s (cyclops-sim replay %s/*.cyrec)\n", record_dir.c_str(),
                record_dir.c_str());
  }
  return 0;
}

struct ServeArgs {
  std::string scenario;
  std::string out_dir;
  std::string seed;
  double duration_s = 0.0;
  double wait_s = 60.0;
  cyclops::apps::ServeOptions served;
};

// Exit codes: 0 the run ran, 2 bad input, 3 the platoon network or the trucks did not come up.
int ServeCommand(const ServeArgs& a) {
  cyclops::Result<Scenario> scenario = LoadScenario(a.scenario, a.seed, a.duration_s);
  if (!scenario.ok()) {
    std::fprintf(stderr, "cyclops-sim: %s\n", scenario.status().message().c_str());
    return 2;
  }
  if (!a.out_dir.empty() && !MakeDirectory(a.out_dir)) {
    return 2;
  }
  if (const cyclops::Status servable = cyclops::sim::CheckServable(*scenario); !servable.ok()) {
    std::fprintf(stderr, "cyclops-sim: %s\n", servable.message().c_str());
    return 2;
  }
  auto served = cyclops::apps::ServedPlatoon::Create(a.served, *scenario);
  if (!served.ok()) {
    std::fprintf(stderr, "cyclops-sim: serve: %s\n", served.status().message().c_str());
    return 3;
  }
  std::printf("serving %s on DDS domain %u; point each truck at its endpoints:\n",
              scenario->name.c_str(), a.served.dds.domain_id);
  for (const std::string& line : (*served)->Endpoints()) {
    std::printf("  %s\n", line.c_str());
  }
  std::fflush(stdout);
  if (const cyclops::Status up = (*served)->WaitForTrucks(a.wait_s); !up.ok()) {
    std::fprintf(stderr, "cyclops-sim: serve: %s\n", up.message().c_str());
    return 3;
  }
  std::printf("every truck is up: the world starts\n");
  std::fflush(stdout);
  cyclops::sim::RunOptions options;
  options.host = served->get();
  cyclops::Result<RunRecord> run = cyclops::sim::RunScenario(*scenario, options);
  if (!run.ok()) {
    std::fprintf(stderr, "cyclops-sim: %s\n", run.status().message().c_str());
    return 2;
  }
  if (!WriteOutputs(*scenario, *run, a.out_dir)) {
    return 1;
  }
  PrintReport(*run, a.out_dir);
  for (const std::string& line : (*served)->Summary()) {
    std::printf("%s\n", line.c_str());
  }
  return 0;
}

// Exit codes: 0 every recording reproduced, 1 one diverged, 2 one could not be replayed.
int ReplayCommand(const std::vector<std::string>& paths, const std::string& mcap,
                  const cyclops::sim::ViewerOptions& viewer) {
  if (!mcap.empty() && paths.size() != 1) {
    std::fprintf(stderr, "cyclops-sim replay: --mcap takes one recording (a truck's own file)\n");
    return 2;
  }
  std::unique_ptr<cyclops::apps::RunViewers> viewers;
  if (!mcap.empty()) {
    auto opened = cyclops::apps::RunViewers::Open(mcap, "", {{"recording", paths.front()}});
    if (!opened.ok()) {
      std::fprintf(stderr, "cyclops-sim: %s\n", opened.status().message().c_str());
      return 2;
    }
    viewers = std::move(opened).value();
  }
  int worst = 0;
  for (const std::string& path : paths) {
    const cyclops::Result<cyclops::sim::SimReplay> r =
        cyclops::sim::ReplayRecording(path, viewers ? viewers->sink() : nullptr, viewer);
    if (!r.ok()) {
      std::fprintf(stderr, "cyclops-sim: %s\n", r.status().message().c_str());
      worst = 2;
      continue;
    }
    const cyclops::truck::ReplayReport& rep = r->report;
    std::printf("%s (%s): %llu inputs (%llu frames, %llu scans, %llu control cycles, %llu starts)",
                path.c_str(), r->truck.c_str(), static_cast<unsigned long long>(rep.inputs),
                static_cast<unsigned long long>(rep.frames),
                static_cast<unsigned long long>(rep.scans),
                static_cast<unsigned long long>(rep.control_steps),
                static_cast<unsigned long long>(rep.starts));
    if (rep.identical) {
      std::printf("; bit-exact: %llu outputs identical%s\n",
                  static_cast<unsigned long long>(rep.outputs_compared),
                  rep.truncated ? " (the recording ends in a torn record)" : "");
    } else {
      std::printf("; DIVERGED after %llu identical outputs: %s\n",
                  static_cast<unsigned long long>(rep.outputs_compared), rep.divergence.c_str());
      worst = std::max(worst, 1);
    }
  }
  if (viewers) {
    if (const cyclops::Status closed = viewers->Close(); !closed.ok()) {
      std::fprintf(stderr, "cyclops-sim: %s\n", closed.message().c_str());
      return 2;
    }
    std::printf("%s\n", viewers->Describe().c_str());
  }
  return worst;
}

int ListCommand(const std::string& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".yaml") {
      files.push_back(entry.path());
    }
  }
  if (ec) {
    std::fprintf(stderr, "cyclops-sim: %s: %s\n", dir.c_str(), ec.message().c_str());
    return 2;
  }
  std::sort(files.begin(), files.end());
  int bad = 0;
  for (const auto& file : files) {
    const cyclops::Result<Scenario> s = Scenario::Load(file.string());
    if (s.ok()) {
      std::printf("%-28s %-22s %s\n", file.filename().string().c_str(), s->name.c_str(),
                  s->description.c_str());
    } else {
      std::printf("%-28s INVALID: %s\n", file.filename().string().c_str(),
                  s.status().message().c_str());
      ++bad;
    }
  }
  return bad == 0 ? 0 : 1;
}

int Main(int argc, char** argv) {
  cyclops::sim::KeepImageWorkOnTheCallingThread();
  CLI::App app{"The Cyclops proving-ground simulator.", "cyclops-sim"};
  app.require_subcommand(1);

  RunArgs run_args;
  auto* run = app.add_subcommand("run", "Run a scenario in lock step and write its report");
  run->add_option("scenario", run_args.scenario, "Scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--out", run_args.out_dir, "Directory for the CSVs, summary.json and figures");
  run->add_option("--seed", run_args.seed, "Override the scenario's seed")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--duration", run_args.duration_s, "Override the scenario's duration, s")
      ->check(CLI::PositiveNumber);
  run->add_flag("--quiet", run_args.quiet, "No progress bar");
  run->add_option("--record", run_args.record_dir,
                  "Record every truck program's inputs and outputs in DIR/<truck>.cyrec");
  run->add_flag("--live", run_args.live,
                "Run in real time on the platoon network: cyclops-center sees the trucks and "
                "its commands replace the scenario's schedule");
  run->add_option("--dds-domain", run_args.dds.domain_id, "With --live: the DDS domain, 0..232")
      ->check(CLI::Range(0, 232));
  run->add_option("--dds-config", run_args.dds.config,
                  "With --live: a Cyclone DDS configuration file (default: loopback only)")
      ->check(CLI::ExistingFile);
  run->add_option("--credentials", run_args.credentials,
                  "With --live: the platoon's credentials (scripts/platoon-credentials.sh): "
                  "DDS Security, each truck as itself")
      ->check(CLI::ExistingDirectory);
  run->add_option("--mcap", run_args.mcap,
                  "Write the run for Foxglove and other viewers as an MCAP file (docs/viewers.md)");
  auto* foxglove = run->add_option(
      "--foxglove", run_args.foxglove,
      "With --live: serve the run to Foxglove (foxglove.websocket.v1) on HOST:PORT");
  run->add_option("--viewer-camera-hz", run_args.viewer.camera_hz,
                  "Camera frames a second for the viewers, per truck (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 30.0));
  run->add_option("--viewer-scene-hz", run_args.viewer.scene_hz,
                  "Poses and boxes a second for the viewers")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 100.0));

  ServeArgs serve_args;
  auto* serve = app.add_subcommand(
      "serve",
      "Serve a scenario's world in real time to one cyclops-truck process per truck (a virtual "
      "OpenCR and an emulated RPLidar on ptys, the camera on a socket, the centre on DDS)");
  serve->add_option("scenario", serve_args.scenario, "Scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  serve->add_option("--dir", serve_args.served.dir, "Directory for the trucks' endpoints")
      ->required();
  serve->add_option("--out", serve_args.out_dir, "Directory for the CSVs, summary.json, figures");
  serve->add_option("--seed", serve_args.seed, "Override the scenario's seed")
      ->check(CLI::NonNegativeNumber);
  serve->add_option("--duration", serve_args.duration_s, "Override the scenario's duration, s")
      ->check(CLI::PositiveNumber);
  serve->add_option("--wait", serve_args.wait_s, "How long to wait for the trucks to come up, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  serve->add_option("--dds-domain", serve_args.served.dds.domain_id, "The DDS domain, 0..232")
      ->check(CLI::Range(0, 232));
  serve
      ->add_option("--dds-config", serve_args.served.dds.config,
                   "A Cyclone DDS configuration file (default: loopback only)")
      ->check(CLI::ExistingFile);
  serve
      ->add_option("--credentials", serve_args.served.credentials,
                   "Sign the centre's commands with DIR/center.key "
                   "(scripts/platoon-credentials.sh)")
      ->check(CLI::ExistingDirectory);
  serve
      ->add_option("--lidar-yaw", serve_args.served.lidar_mounting_yaw_deg,
                   "Where the lidars' 0 direction points, degrees (the trucks' "
                   "lidar.mounting_yaw_deg)")
      ->capture_default_str();

  std::vector<std::string> recordings;
  auto* replay = app.add_subcommand(
      "replay", "Replay truck recordings (run --record) and check every output bit for bit");
  replay->add_option("recordings", recordings, "Recording files (.cyrec)")
      ->required()
      ->check(CLI::ExistingFile);
  std::string replay_mcap;
  cyclops::sim::ViewerOptions replay_viewer;
  replay->add_option("--mcap", replay_mcap,
                     "Write the replayed truck for Foxglove and other viewers as an MCAP file");
  replay
      ->add_option("--viewer-camera-hz", replay_viewer.camera_hz,
                   "Camera frames a second for the viewers (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 30.0));

  std::string dir = DefaultScenarioDir();
  auto* list = app.add_subcommand("list", "List the shipped scenarios");
  list->add_option("--dir", dir, "Scenario directory")->capture_default_str();

  cyclops::tools::SweepOptions sweep_options;
  sweep_options.self = argv[0];
  std::size_t only = 0;
  auto* sweep = app.add_subcommand(
      "sweep", "Run a grid or Monte Carlo sweep over a scenario, on every core or a cluster");
  sweep->add_option("sweep", sweep_options.sweep_file, "Sweep file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  sweep->add_option("--out", sweep_options.out_dir, "Directory for runs/ and sweep.csv")
      ->required();
  sweep->add_option("--jobs", sweep_options.jobs, "Parallel runs (default: every core)");
  auto* only_option =
      sweep->add_option("--only", only, "Run this one point (a cluster job) and stop");
  std::size_t sample = 0;
  auto* sample_option = sweep->add_option(
      "--sample", sample,
      "Run (or merge) only this many points, spread over every case and grid value");
  sweep->add_flag("--merge", sweep_options.merge, "Merge the finished points into sweep.csv");
  sweep
      ->add_option("--emit", sweep_options.emit,
                   "Print the job list for GNU parallel, or a Slurm array script")
      ->check(CLI::IsMember({"parallel", "slurm"}));

  CLI11_PARSE(app, argc, argv);
  if (run->parsed() && foxglove->count() > 0 && !run_args.live) {
    std::fprintf(stderr, "cyclops-sim run: --foxglove serves a live run: add --live\n");
    return 2;
  }
  if (run->parsed()) {
    return RunCommand(run_args);
  }
  if (serve->parsed()) {
    return ServeCommand(serve_args);
  }
  if (replay->parsed()) {
    return ReplayCommand(recordings, replay_mcap, replay_viewer);
  }
  if (sweep->parsed()) {
    if (only_option->count() > 0) {
      sweep_options.only = only;
    }
    if (sample_option->count() > 0) {
      sweep_options.sample = sample;
    }
    return cyclops::tools::SweepCommand(sweep_options);
  }
  return ListCommand(dir);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cyclops-sim: %s\n", e.what());
    return 1;
  }
}
