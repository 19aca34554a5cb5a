#include "cyclops/sim/sweep.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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
  const std::string row = Sweep::TableRow(0, sweep->PointAt(0), *run);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ','));
  EXPECT_EQ(row.rfind("0,4,", 0), 0u) << row;
}

}  // namespace
}  // namespace cyclops::sim
