#include "cyclops/sim/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "cyclops/sim/campaign_report.hpp"
#include "cyclops/sim/runner.hpp"

namespace cyclops::sim {
namespace {

// A sweep file over the shipped Scenario 2, written to a temporary directory.
std::string WriteSweep(const std::string& body) {
  static int counter = 0;
  const auto path = std::filesystem::temp_directory_path() /
                    ("cyclops_sweep_test_" + std::to_string(++counter) + ".yaml");
  std::ofstream(path) << "scenario: " << CYCLOPS_SOURCE_DIR
                      << "/config/scenarios/paper_scenario2.yaml\n"
                      << body;
  return path.string();
}

TEST(Sweep, AGridTimesMonteCarloRunsNumbersEveryCombination) {
  const Result<Sweep> sweep = Sweep::Load(WriteSweep(R"(
grid:
  target_gap_m: [0.6, 0.8]
  seed: [1, 2, 3]
monte_carlo: {runs: 2, seed: 9, uniform: {network.loss: [0.0, 0.3]}}
)"));
  ASSERT_TRUE(sweep.ok()) << sweep.status().message();
  EXPECT_EQ(sweep->size(), 12u);
  const auto p0 = sweep->PointAt(0);
  const auto p1 = sweep->PointAt(1);
  const auto p2 = sweep->PointAt(2);
  ASSERT_EQ(p0.size(), 3u);
  EXPECT_EQ(p0[0], std::make_pair(std::string("target_gap_m"), 0.6));
  EXPECT_EQ(p0[1].second, 1.0);
  EXPECT_EQ(p1[1].second, 1.0);  // the Monte Carlo draw varies fastest
  EXPECT_NE(p0[2].second, p1[2].second);
  EXPECT_EQ(p2[1].second, 2.0);  // then the last grid parameter
  EXPECT_EQ(sweep->PointAt(11)[0].second, 0.8);
  for (std::size_t k = 0; k < sweep->size(); ++k) {
    const double loss = sweep->PointAt(k)[2].second;
    EXPECT_GE(loss, 0.0);
    EXPECT_LT(loss, 0.3);
    EXPECT_EQ(loss, sweep->PointAt(k)[2].second);  // a pure function of the seed
  }
  const Result<Scenario> s = sweep->ScenarioAt(11);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->seed, 3u);
  EXPECT_DOUBLE_EQ(s->TargetsAt(30.0).gap_m, 0.8);  // the schedule's ramp replaced
  EXPECT_DOUBLE_EQ(s->initial_gap_m, 0.8);
  EXPECT_DOUBLE_EQ(s->TargetsAt(30.0).speed_mps, 1.0);  // the speed schedule kept
}

TEST(Sweep, RefusesUnknownParametersBadRangesAndInvalidPoints) {
  EXPECT_NE(
      Sweep::Load(WriteSweep("grid: {warp_factor: [1]}\n")).status().message().find("warp_factor"),
      std::string::npos);
  EXPECT_NE(Sweep::Load(WriteSweep("monte_carlo: {runs: 3, uniform: {network.loss: [0.5, 0.1]}}\n"))
                .status()
                .message()
                .find("[low, high]"),
            std::string::npos);
  const std::string message =
      Sweep::Load(WriteSweep("grid: {network.loss: [0.1, 2.0]}\n")).status().message();
  EXPECT_NE(message.find("run 1"), std::string::npos) << message;
  EXPECT_NE(message.find("probability"), std::string::npos) << message;
  EXPECT_FALSE(Sweep::Load(WriteSweep("")).ok());
  EXPECT_NE(Sweep::Load(WriteSweep("grid: {max_speed_mps: [1.6, 2.4]}\n"))
                .status()
                .message()
                .find("firmware's speed limit"),
            std::string::npos);
}

TEST(Sweep, ARowSummarisesARun) {
  const Result<Sweep> sweep = Sweep::Load(WriteSweep("grid: {duration_s: [4]}\n"));
  ASSERT_TRUE(sweep.ok()) << sweep.status().message();
  const Result<RunRecord> run = RunScenario(*sweep->ScenarioAt(0));
  ASSERT_TRUE(run.ok());
  const std::string header = sweep->TableHeader();
  const std::string row = sweep->TableRow(0, *run);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ','));
  EXPECT_EQ(row.rfind("0,4,", 0), 0u) << row;
}

TEST(Sweep, CasesReplaceTheScenariosKeysAndShiftMovesTheWholeScene) {
  const Result<Sweep> sweep = Sweep::Load(WriteSweep(R"(
cases:
  - {name: crash/FV1, faults: [{kind: jetson_crash, truck: FV1, at_s_m: 8}]}
  - {name: obstacle/beside, expect: drive_on, obstacles: [{s_m: 16, lateral_m: 0.35}]}
grid:
  shift_s_m: [0, 10, 20]
  target_speed_mps: [0.8, 1.5]
)"));
  ASSERT_TRUE(sweep.ok()) << sweep.status().message();
  EXPECT_EQ(sweep->size(), 12u);
  EXPECT_EQ(sweep->points_per_case(), 6u);
  EXPECT_EQ(sweep->CaseAt(5).name, "crash/FV1");
  EXPECT_EQ(sweep->CaseAt(6).name, "obstacle/beside");
  EXPECT_EQ(sweep->CaseAt(6).expect, CaseOutcome::kDriveOn);
  const Result<Scenario> crash = sweep->ScenarioAt(3);  // shift 10
  ASSERT_TRUE(crash.ok());
  EXPECT_DOUBLE_EQ(*crash->faults.at(0).at_s_m, 18.0);
  EXPECT_DOUBLE_EQ(crash->start_s_m, sweep->cases[0].scenario.start_s_m + 10.0);
  EXPECT_TRUE(crash->obstacles.empty());
  const Result<Scenario> beside = sweep->ScenarioAt(11);  // shift 20
  ASSERT_TRUE(beside.ok());
  EXPECT_DOUBLE_EQ(beside->obstacles.at(0).s_m, 36.0);
  EXPECT_EQ(beside->name, "paper-scenario-2");  // the rest is the scenario's
  EXPECT_NE(sweep->TableHeader().find("run,case,shift_s_m,target_speed_mps"), std::string::npos);
}

TEST(Sweep, RefusesBadCases) {
  EXPECT_NE(Sweep::Load(WriteSweep("cases: [{faults: []}]\n")).status().message().find("name"),
            std::string::npos);
  EXPECT_NE(Sweep::Load(WriteSweep("cases: [{name: a}, {name: a}]\n"))
                .status()
                .message()
                .find("two cases are named 'a'"),
            std::string::npos);
  const std::string bad_key =
      Sweep::Load(WriteSweep("cases: [{name: a, faults: [{kind: melt, truck: LV, t_s: 1}]}]\n"))
          .status()
          .message();
  EXPECT_NE(bad_key.find("case 'a'"), std::string::npos) << bad_key;
  EXPECT_NE(bad_key.find("unknown fault 'melt'"), std::string::npos) << bad_key;
  EXPECT_NE(Sweep::Load(WriteSweep("cases: [{name: a, expect: maybe}]\n"))
                .status()
                .message()
                .find("not stop, drive_on or either"),
            std::string::npos);
}

TEST(Sweep, ChecksNameEveryWayARunFails) {
  const Result<Sweep> sweep = Sweep::Load(WriteSweep(R"(
cases:
  - {name: crash/FV1, faults: [{kind: jetson_crash, truck: FV1, at_s_m: 8}]}
  - {name: noise, expect: drive_on, faults: [{kind: lidar_noise, truck: LV, t_s: 1}]}
checks: {lane_departures: 0, collisions: 0, min_gap_fraction: 0.4, outcome: true}
)"));
  ASSERT_TRUE(sweep.ok()) << sweep.status().message();
  RunRecord run;
  run.trucks.resize(3);
  run.trucks[0].name = "LV";
  run.trucks[1].name = "FV1";
  run.trucks[2].name = "FV2";
  run.onsets.push_back({"jetson_crash", "FV1", 5.0, 8.0, 0.0, 0.0});
  for (TruckMetrics& m : run.trucks) {
    m.min_gap_fraction = 0.9;
  }
  run.trucks[0].final_speed_mps = 1.2;  // ahead of the crashed truck: may drive on
  EXPECT_TRUE(sweep->Failures(0, run).empty());
  run.trucks[2].min_gap_fraction = 0.3;
  run.trucks[1].final_speed_mps = 0.4;
  run.trucks[2].final_lane_use = 1.2;
  run.trucks[2].lane_departures_s = {7.0};
  const std::vector<std::string> why = sweep->Failures(0, run);
  ASSERT_EQ(why.size(), 4u);
  EXPECT_EQ(why[0], "1 lane departures");
  EXPECT_EQ(why[1], "FV2 gap down to 30% of its reference");
  EXPECT_EQ(why[2], "FV1 still rolling at 0.4 m/s");
  EXPECT_EQ(why[3], "FV2 stopped outside its lane");
  // A case that must drive on fails where a truck stood.
  RunRecord stood = run;
  stood.onsets = {{"lidar_noise", "LV", 1.0, 3.0, 0.0, 0.0}};
  for (TruckMetrics& m : stood.trucks) {
    const std::string name = m.name;
    m = TruckMetrics{};
    m.name = name;
    m.min_gap_fraction = 0.9;
    m.final_speed_mps = 0.8;
  }
  EXPECT_TRUE(sweep->Failures(1, stood).empty());
  stood.trucks[2].final_speed_mps = 0.0;
  ASSERT_EQ(sweep->Failures(1, stood).size(), 1u);
  EXPECT_EQ(sweep->Failures(1, stood)[0], "FV2 did not drive on (0 m/s)");
}

TEST(CampaignReport, TablesEachKindListsTheFailuresAndMapsTheOnsets) {
  const Result<Sweep> sweep = Sweep::Load(WriteSweep(R"(
cases:
  - {name: crash/LV, faults: [{kind: jetson_crash, truck: LV, at_s_m: 8}]}
  - {name: crash/FV1, faults: [{kind: jetson_crash, truck: FV1, at_s_m: 8}]}
  - {name: estop, faults: [{kind: center_estop, at_s_m: 8}]}
grid: {target_speed_mps: [0.8, 1.5]}
checks: {collisions: 0, min_gap_fraction: 0.4, outcome: true}
)"));
  ASSERT_TRUE(sweep.ok()) << sweep.status().message();
  std::vector<std::string> rows;
  for (std::size_t k = 0; k < sweep->size(); ++k) {
    RunRecord run;
    run.trucks.resize(2);
    run.trucks[0].name = "LV";
    run.trucks[1].name = "FV1";
    run.trucks[1].min_gap_fraction = k == 3 ? 0.2 : 0.8;  // crash/FV1 at 1.5 m/s
    run.onsets = {{"x", "LV", 3.0, 8.0, 10.0 + static_cast<double>(k), 0.5}};
    rows.push_back(sweep->TableRow(k, run));
  }
  const auto dir = std::filesystem::temp_directory_path() / "cyclops_campaign_report_test";
  std::filesystem::create_directories(dir);
  const Result<CampaignSummary> summary =
      WriteCampaignReport(*sweep, sweep->TableHeader(), rows, dir.string());
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  EXPECT_EQ(summary->runs, 6u);
  EXPECT_EQ(summary->failed, 1u);
  std::ifstream in(dir / "report.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("| crash | 4 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| estop | 2 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| crash/FV1 | 2 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 3 | crash/FV1 | 1.5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("FV1 gap down to 20% of its reference"), std::string::npos) << md;
  EXPECT_GT(std::filesystem::file_size(dir / "failures.png"), 1000u);
}

// The campaign's ctest sample: every case, and every value of every grid key, in 70 runs.
TEST(Sweep, ASampleCoversEveryCaseAndEveryGridValue) {
  const Result<Sweep> sweep =
      Sweep::Load(std::string(CYCLOPS_SOURCE_DIR) + "/config/sweeps/fault_campaign.yaml");
  ASSERT_TRUE(sweep.ok()) << sweep.status().message();
  const std::vector<std::size_t> sample = sweep->Sample(70);
  ASSERT_EQ(sample.size(), 70u);
  EXPECT_TRUE(std::is_sorted(sample.begin(), sample.end()));
  EXPECT_EQ(std::adjacent_find(sample.begin(), sample.end()), sample.end());
  std::set<std::string> cases;
  std::map<std::string, std::set<double>> values;
  for (const std::size_t k : sample) {
    cases.insert(sweep->CaseAt(k).name);
    for (const auto& [key, value] : sweep->PointAt(k)) {
      values[key].insert(value);
    }
  }
  EXPECT_EQ(cases.size(), sweep->cases.size());
  for (const auto& [key, grid_values] : sweep->grid) {
    // Every speed and gap; the onsets spread round the whole lap.
    EXPECT_GE(values[key].size(), std::min<std::size_t>(grid_values.size(), 20u)) << key;
  }
  EXPECT_EQ(sweep->Sample(70), sample);  // deterministic
}

}  // namespace
}  // namespace cyclops::sim
