#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "tractor_coop_core/sim/BatchSimulator.hpp"

namespace tractor_coop {
namespace {

const std::string kScenarios = std::string(TRACTOR_COOP_REPO_DIR) + "/config/scenarios";

ScenarioOptions load(const std::string& name) { return ScenarioOptions::fromFile(kScenarios + "/" + name + ".yaml"); }

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(BatchSimulator, SameSeedSameResultBitForBit) {
  const ScenarioOptions s = load("adjacent_rectangle");
  const RunResult a = runScenario(s);
  const RunResult b = runScenario(s);
  EXPECT_EQ(metricsToJson(a.metrics), metricsToJson(b.metrics));
  ASSERT_EQ(a.series.size(), b.series.size());
  ASSERT_GT(a.series.size(), 100u);
  for (std::size_t i = 0; i < a.series.size(); ++i) {
    for (int k = 0; k < 2; ++k) {
      ASSERT_TRUE(sameBits(a.series[i].x[k], b.series[i].x[k])) << "row " << i;
      ASSERT_TRUE(sameBits(a.series[i].y[k], b.series[i].y[k])) << "row " << i;
      ASSERT_TRUE(sameBits(a.series[i].yaw[k], b.series[i].yaw[k])) << "row " << i;
      ASSERT_TRUE(sameBits(a.series[i].v[k], b.series[i].v[k])) << "row " << i;
    }
  }
}

TEST(BatchSimulator, OtherSeedOtherNoise) {
  ScenarioOptions s = load("adjacent_rectangle");
  s.sim.time_limit = 60.0;  // a minute is enough to see different sensor noise
  const RunResult a = runScenario(s);
  s.sim.seed = 7;
  const RunResult b = runScenario(s);
  ASSERT_EQ(a.series.size(), b.series.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.series.size(); ++i) differs = differs || a.series[i].y[0] != b.series[i].y[0];
  EXPECT_TRUE(differs);
}

TEST(BatchSimulator, TimeLimitEndsTheRunAsAFailure) {
  ScenarioOptions s = load("adjacent_rectangle");
  s.sim.time_limit = 30.0;
  const RunResult r = runScenario(s);
  EXPECT_FALSE(r.metrics.failure.empty());
  EXPECT_NEAR(r.metrics.total_time, 30.0, 1e-9);
  EXPECT_FALSE(r.metrics.coverage_ok);
  EXPECT_NEAR(r.series.back().t, 30.0, 1e-9);
  EXPECT_EQ(r.series.size(), 60u);  // every 0.5 s
}

TEST(BatchSimulator, SingleTractorCoversTheFieldWithoutWaiting) {
  const RunResult r = runScenario(load("single"));
  const RunMetrics& m = r.metrics;
  EXPECT_TRUE(m.failure.empty()) << m.failure;
  EXPECT_TRUE(m.coverage_ok);
  ASSERT_EQ(m.tractors.size(), 1u);
  EXPECT_TRUE(m.tractors[0].route_done);
  EXPECT_EQ(m.tractors[0].total_wait, 0.0);
  EXPECT_EQ(m.turns, 11);
  // 12 swaths of 100 m at 3 km/h take 24 min alone; 11 turns come on top.
  EXPECT_GT(m.total_time, 1440.0 + 11 * 40.0);
  EXPECT_TRUE(std::isnan(m.min_zone_distance));
  // The straight-swath tracking target of the tracker (paper: RT1 RMS 0.05 m).
  EXPECT_LE(m.tractors[0].lateral_rms_pass, 0.05);
}

TEST(BatchSimulator, BaselineGivesTheEfficiency) {
  const ScenarioOptions s = load("adjacent_rectangle");
  const RunResult r = runWithBaseline(s);
  const RunResult single = runScenario(s.singleBaseline());
  EXPECT_EQ(r.metrics.single_total_time, single.metrics.total_time);
  EXPECT_DOUBLE_EQ(r.metrics.efficiency_improvement, single.metrics.total_time / r.metrics.total_time - 1.0);
}

// The honest baseline: the best single-tractor plan among the orders the planner offers is never
// slower than the scenario's own (adjacent) baseline, and both efficiency definitions are filled.
TEST(BatchSimulator, BestSinglePlanIsTheFastestCandidate) {
  const ScenarioOptions s = load("adjacent_rectangle");
  const RunMetrics m = runWithBaseline(s).metrics;
  const std::vector<SinglePlanCandidate> candidates = singlePlanCandidates(s);
  ASSERT_GE(candidates.size(), 2u);
  EXPECT_EQ(candidates.front().name, "adjacent");
  double fastest = 1e300;
  std::string fastest_name;
  for (const SinglePlanCandidate& c : candidates) {
    ScenarioOptions single = s.singleBaseline();
    single.plan = c.plan;
    const RunMetrics r = runScenario(single).metrics;
    if (r.failure.empty() && r.coverage_ok && r.total_time < fastest) {
      fastest = r.total_time;
      fastest_name = c.name;
    }
  }
  EXPECT_EQ(m.best_single_plan, fastest_name);
  EXPECT_EQ(m.best_single_total_time, fastest);
  EXPECT_LE(m.best_single_total_time, m.single_total_time);
  EXPECT_DOUBLE_EQ(m.efficiency_improvement_best, fastest / m.total_time - 1.0);
  EXPECT_DOUBLE_EQ(m.efficiency_per_robot, m.single_total_time / (2.0 * m.total_time));
  EXPECT_DOUBLE_EQ(m.efficiency_per_robot_best, fastest / (2.0 * m.total_time));
}

TEST(BatchSimulator, WaitsAreCountedPerTurnAndAddUp) {
  const RunResult r = runScenario(load("adjacent_rectangle"));
  const RunMetrics& m = r.metrics;
  ASSERT_EQ(m.turns, 5);
  for (const TractorMetrics& t : m.tractors) {
    ASSERT_EQ(t.wait_per_turn.size(), 5u);
    double sum = 0.0;
    for (double w : t.wait_per_turn) sum += w;
    EXPECT_LE(sum, t.total_wait + 1e-9);  // holds outside turn episodes count in total_wait only
    EXPECT_NEAR(t.mean_wait_per_turn, sum / 5.0, 1e-9);
    // The time series marks the holds: about total_wait / 0.5 s rows.
    int held_rows = 0;
    const int k = t.id == "rt1" ? 0 : 1;
    for (const TimeSeriesRow& row : r.series) held_rows += row.held[k];
    EXPECT_NEAR(held_rows * 0.5, t.total_wait, 2.0 + 0.05 * t.total_wait) << t.id;
  }
}

}  // namespace
}  // namespace tractor_coop
