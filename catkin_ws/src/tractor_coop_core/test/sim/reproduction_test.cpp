// Reproduction of Zhang & Noguchi 2016's simulation results from freshly computed runs (nothing is
// read from a stored file): the orderings, waits within 25 % of the paper's Table 1, efficiencies
// within 5 percentage points, and the safety invariants in every scenario. docs/reproduction.md
// (scripts/reproduce) shows the same figures side by side.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "tractor_coop_core/sim/BatchSimulator.hpp"

namespace tractor_coop {
namespace {

const std::string kScenarios = std::string(TRACTOR_COOP_REPO_DIR) + "/config/scenarios";

class Reproduction : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (const char* name : {"adjacent_circle", "adjacent_rectangle", "skip1", "skip2", "spacing34", "field500"})
      runs()[name] = runWithBaseline(ScenarioOptions::fromFile(kScenarios + "/" + name + ".yaml")).metrics;
  }
  static std::map<std::string, RunMetrics>& runs() {
    static std::map<std::string, RunMetrics> r;
    return r;
  }
  static const RunMetrics& run(const std::string& name) { return runs().at(name); }
  static double wait(const std::string& name, int tractor) { return run(name).tractors.at(tractor).mean_wait_per_turn; }
};

// Table 1 of the paper: mean wait per headland turn, s.
struct PaperWaits {
  const char* scenario;
  double rt1;
  double rt2;
};
constexpr PaperWaits kTable1[] = {
    {"adjacent_rectangle", 25.5, 24.4}, {"skip1", 17.6, 16.2}, {"skip2", 12.4, 11.2}, {"adjacent_circle", 40.8, 38.3}};

TEST_F(Reproduction, EveryScenarioIsSafeCompleteAndCovered) {
  for (const auto& [name, m] : runs()) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(m.failure.empty()) << m.failure;
    EXPECT_FALSE(m.deadlock);
    EXPECT_TRUE(m.coverage_ok) << "every swath exactly once";
    for (const TractorMetrics& t : m.tractors) EXPECT_TRUE(t.route_done) << t.id;
    EXPECT_FALSE(m.collision) << "min zone distance " << m.min_zone_distance << " m at " << m.min_zone_distance_time
                              << " s";
    EXPECT_GE(m.min_zone_distance, 0.0);
    EXPECT_GE(m.min_zone_distance_both_moving, m.zone_limit) << "zone distance below the limit while both moved";
  }
}

TEST_F(Reproduction, OrderingsHold) {
  EXPECT_GT(wait("adjacent_circle", 0), wait("adjacent_rectangle", 0)) << "circle waits longer than rectangle (RT1)";
  EXPECT_GT(wait("adjacent_circle", 1), wait("adjacent_rectangle", 1)) << "circle waits longer than rectangle (RT2)";
  EXPECT_LT(wait("skip1", 0), wait("adjacent_rectangle", 0)) << "skip 1 < adjacent (RT1)";
  EXPECT_LT(wait("skip2", 0), wait("skip1", 0)) << "skip 2 < skip 1 (RT1)";
  EXPECT_LT(wait("skip1", 1), wait("adjacent_rectangle", 1)) << "skip 1 < adjacent (RT2)";
  EXPECT_LT(wait("skip2", 1), wait("skip1", 1)) << "skip 2 < skip 1 (RT2)";
  EXPECT_LT(run("adjacent_rectangle").efficiency_improvement, run("spacing34").efficiency_improvement)
      << "a longer spacing removes the waits";
  EXPECT_LT(run("adjacent_rectangle").efficiency_improvement, run("field500").efficiency_improvement)
      << "longer rows dilute the turns";
}

TEST_F(Reproduction, WaitsWithin25PercentOfTable1) {
  for (const PaperWaits& p : kTable1) {
    SCOPED_TRACE(p.scenario);
    EXPECT_NEAR(wait(p.scenario, 0), p.rt1, 0.25 * p.rt1) << "RT1";
    EXPECT_NEAR(wait(p.scenario, 1), p.rt2, 0.25 * p.rt2) << "RT2";
  }
}

TEST_F(Reproduction, EfficienciesWithin5Points) {
  EXPECT_NEAR(run("adjacent_rectangle").efficiency_improvement, 0.742, 0.05) << "paper: 19.8 vs 34.5 min";
  EXPECT_NEAR(run("spacing34").efficiency_improvement, 34.5 / 17.23 - 1.0, 0.05) << "paper: 17.23 min, ~100 %";
  EXPECT_NEAR(run("field500").efficiency_improvement, 0.925, 0.05) << "paper: 92.5 %";
}

TEST_F(Reproduction, WorkTimesNearThePaper) {
  // Not a stated target; the paper's absolute times, within the same 25 % as the waits.
  EXPECT_NEAR(run("adjacent_rectangle").total_time / 60.0, 19.8, 0.25 * 19.8);
  EXPECT_NEAR(run("adjacent_rectangle").single_total_time / 60.0, 34.5, 0.25 * 34.5);
  EXPECT_NEAR(run("spacing34").total_time / 60.0, 17.23, 0.25 * 17.23);
}

}  // namespace
}  // namespace tractor_coop
