// The simulator's speed: the real-time factor of paper Scenario 1 (three trucks, each its real
// firmware core at 1 kHz and its truck stack at 30 Hz) with ground-truth perception, with every
// camera frame rendered, and with the real perception on every frame and scan (as shipped), and
// the wall time each added truck costs, up to 10 trucks, with ground truth and with perception.
// Prints one line per figure: BENCH <name> <value> <unit>. One core: the runner is serial.
// Each figure is the best of a few runs (and Scenario 1's with perception also their median):
// on a shared machine a run is only ever slowed by others, so the fastest is the nearest to
// the simulator's own cost.
//
//   usage: bench_sim_rtf [config/scenarios/paper_scenario1.yaml]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cyclops/sim/runner.hpp"

namespace {

using cyclops::sim::RunRecord;
using cyclops::sim::Scenario;

double Rtf(const Scenario& scenario) {
  const cyclops::Result<RunRecord> run = cyclops::sim::RunScenario(scenario);
  if (!run.ok()) {
    std::fprintf(stderr, "bench_sim_rtf: %s\n", run.status().message().c_str());
    std::exit(1);
  }
  return run->real_time_factor();
}

// The real-time factors of `runs` runs, fastest first.
std::vector<double> Rtfs(const Scenario& scenario, int runs) {
  std::vector<double> rtf;
  for (int i = 0; i < runs; ++i) {
    rtf.push_back(Rtf(scenario));
  }
  std::sort(rtf.rbegin(), rtf.rend());
  return rtf;
}

}  // namespace

int main(int argc, char** argv) {
  cyclops::sim::KeepImageWorkOnTheCallingThread();
  const std::string path =
      argc > 1 ? argv[1]
               : std::string(CYCLOPS_SOURCE_DIR) + "/config/scenarios/paper_scenario1.yaml";
  cyclops::Result<Scenario> loaded = Scenario::Load(path);
  if (!loaded.ok()) {
    std::fprintf(stderr, "bench_sim_rtf: %s\n", loaded.status().message().c_str());
    return 1;
  }
  Scenario perceived = *loaded;
  perceived.perception.mode = cyclops::sim::PerceptionMode::kSensors;
  perceived.camera.render = true;
  Scenario scenario = *loaded;
  scenario.perception.mode = cyclops::sim::PerceptionMode::kGroundTruth;
  scenario.camera.render = false;
  std::printf("BENCH sim_rtf_scenario1_ground_truth %.1f x\n", Rtfs(scenario, 3).front());
  Scenario with_camera = scenario;
  with_camera.camera.render = true;
  with_camera.duration_s = 20.0;
  std::printf("BENCH sim_rtf_scenario1_camera %.2f x\n", Rtfs(with_camera, 3).front());
  const std::vector<double> perceived_rtf = Rtfs(perceived, 5);
  std::printf("BENCH sim_rtf_scenario1_perception %.2f x\n", perceived_rtf.front());
  std::printf("BENCH sim_rtf_scenario1_perception_median %.2f x\n", perceived_rtf[2]);

  // Trucks in a line on the oval at 0.8 m/s: wall seconds per simulated second. With
  // perception over 10 s, which still includes most of the floor's baking (a lap is 48 m).
  const auto per_truck = [](const Scenario& base, double duration_s, const char* suffix) {
    double previous = 0.0;
    for (std::uint32_t n = 1; n <= 10; ++n) {
      Scenario s = base;
      s.duration_s = duration_s;
      s.trucks.clear();
      for (std::uint32_t i = 0; i < n; ++i) {
        s.trucks.push_back({i == 0 ? "LV" : "FV" + std::to_string(i), i});
      }
      s.schedule = {{0.0, 0.8, 1.2, 0.0, false, false}};
      const double cost = 1.0 / Rtfs(s, 2).front();
      std::printf("BENCH sim_wall_per_sim_s_%02u_trucks%s %.2f ms\n", n, suffix, cost * 1e3);
      if (n > 1) {
        std::printf("BENCH sim_cost_of_truck_%02u%s %.2f ms\n", n, suffix, (cost - previous) * 1e3);
      }
      previous = cost;
    }
  };
  per_truck(scenario, 20.0, "");
  per_truck(perceived, 10.0, "_perception");
  return 0;
}
