#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/sim/RunRecorder.hpp"
#include "tractor_coop_core/sim/Scenario.hpp"

namespace tractor_coop {
namespace {

const std::string kRepo = TRACTOR_COOP_REPO_DIR;

// One tractor, route pass (segment 0, swath 0, x 0 -> 10) / turn (1) / pass (2, swath 1, x 10 -> 0).
RunRecorderOptions singleOptions() {
  RunRecorderOptions o;
  o.header.scenario = "synthetic";
  o.header.mode = "single";
  o.tractors = 1;
  o.footprints[0] = TractorFootprint{2.0, 3.0, 1.0};
  o.record_period = 1.0;
  o.turns = 1;
  o.swaths = 2;
  o.swath_width = 2.0;
  o.segments = {3, 0};
  o.passes[0] = {RecorderPass{0, 0, {0.0, 1.0}, {10.0, 1.0}}, RecorderPass{2, 1, {10.0, 3.0}, {0.0, 3.0}}};
  return o;
}

RecorderTractorSample at(double x, double y, double speed, int tf, std::size_t segment, int pass) {
  RecorderTractorSample s;
  s.pose = Pose2{x, y, 0.0};
  s.speed = speed;
  s.turn_state = tf;
  s.segment = segment;
  s.pass_index = pass;
  return s;
}

// Drives the single route with 1 s samples: 10 s on pass 0 at 1 m/s (lateral error 0.1 m), 6 s of
// turn of which samples 13..14 are held, 10 s on pass 1, done at t = 26.
RunRecorder driveSingle(double pass0_end_x = 10.0) {
  RunRecorder r(singleOptions());
  RecorderSample s;
  for (int k = 0; k <= 26; ++k) {
    s.t = k;
    RecorderTractorSample& x = s.tractors[0];
    if (k <= 10) {
      x = at(k * pass0_end_x / 10.0, 1.0, 1.0, 0, 0, 0);
      x.lateral_error = 0.1;
    } else if (k <= 16) {
      x = at(pass0_end_x, 2.0, 1.0, 3, 1, 0);
      x.lateral_error = 0.3;
      x.held = k == 13 || k == 14;
      if (x.held) x.speed = 0.0;
    } else {
      x = at(10.0 - (k - 16), 3.0, 1.0, 0, 2, 1);
      x.lateral_error = -0.1;
      x.route_done = k == 26;
    }
    r.add(s);
  }
  return r;
}

TEST(RunRecorder, SingleRunTimesWaitsAndTurnFigures) {
  const RunRecorder r = driveSingle();
  ASSERT_TRUE(r.allDone());
  const RunMetrics m = r.metrics();
  EXPECT_EQ(m.mode, "single");
  EXPECT_DOUBLE_EQ(m.total_time, 26.0);
  ASSERT_EQ(m.tractors.size(), 1u);
  const TractorMetrics& t = m.tractors[0];
  EXPECT_TRUE(t.route_done);
  EXPECT_DOUBLE_EQ(t.finish_time, 26.0);
  EXPECT_DOUBLE_EQ(t.total_wait, 2.0);  // samples 13 and 14, 1 s each
  EXPECT_EQ(t.stops, 1);
  // Single mode has no turn episodes: no per-turn waits, as in the batch simulator.
  ASSERT_EQ(t.wait_per_turn.size(), 1u);
  EXPECT_DOUBLE_EQ(t.wait_per_turn[0], 0.0);
  // Turning from the interval ending at t = 11 to the one ending at t = 17: 7 s, 2 s of it held.
  EXPECT_DOUBLE_EQ(t.turn_time_mean, 7.0);
  EXPECT_DOUBLE_EQ(t.turn_drive_time_mean, 5.0);
  // 26 intervals of 1 s at 1 m/s, minus the two held ones.
  EXPECT_DOUBLE_EQ(t.distance_travelled, 24.0);
  EXPECT_NEAR(t.lateral_rms_pass, 0.1, 1e-12);
  EXPECT_NEAR(t.lateral_rms_turn, 0.3, 1e-12);
  EXPECT_NEAR(t.max_abs_lateral_pass, 0.1, 1e-12);
  EXPECT_TRUE(std::isnan(m.min_zone_distance));  // single mode: no distances
  EXPECT_EQ(m.swath_coverage, (std::vector<int>{1, 1}));
  EXPECT_TRUE(m.coverage_ok);
  EXPECT_EQ(r.passesDone(), 2);
  EXPECT_EQ(r.passesTotal(), 2);
}

TEST(RunRecorder, PassLeftShortOfItsEndIsNotCovered) {
  const RunMetrics m = driveSingle(7.0).metrics();  // pass 0 left 3 m before its end
  EXPECT_EQ(m.swath_coverage, (std::vector<int>{0, 1}));
  EXPECT_FALSE(m.coverage_ok);
}

TEST(RunRecorder, TimeSeriesEveryRecordPeriod) {
  const RunRecorder r = driveSingle();
  // First sample at t = 0, rows from t = 1 every second up to the last sample at 26.
  ASSERT_EQ(r.series().size(), 26u);
  EXPECT_DOUBLE_EQ(r.series().front().t, 1.0);
  EXPECT_DOUBLE_EQ(r.series().back().t, 26.0);
  EXPECT_EQ(r.series()[12].held[0], 1);  // t = 13
  EXPECT_EQ(r.series()[12].turn_state[0], 3);
}

TEST(RunRecorder, ProgressCountsFinishedPasses) {
  RunRecorder r(singleOptions());
  RecorderSample s;
  s.tractors[0] = at(0.0, 1.0, 1.0, 0, 0, 0);
  r.add(s);
  EXPECT_EQ(r.passesDone(), 0);
  s.t = 1.0;
  s.tractors[0] = at(10.0, 2.0, 1.0, 3, 1, 0);
  r.add(s);
  EXPECT_EQ(r.passesDone(), 1);
  EXPECT_FALSE(r.allDone());
  const RunMetrics m = r.metrics("time limit 1 s reached");
  EXPECT_TRUE(m.deadlock);
  EXPECT_EQ(m.failure, "time limit 1 s reached");
  EXPECT_FALSE(m.tractors[0].route_done);
  EXPECT_DOUBLE_EQ(m.total_time, 1.0);
}

TEST(RunRecorder, TimeMustIncrease) {
  RunRecorder r(singleOptions());
  RecorderSample s;
  s.t = 5.0;
  r.add(s);
  try {
    r.add(s);
    FAIL() << "a repeated time was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("sample.t = 5"), std::string::npos) << e.what();
  }
}

TEST(RunRecorder, OptionsAreValidated) {
  RunRecorderOptions o = singleOptions();
  o.passes[0][1].segment = 3;  // the route has 3 segments
  EXPECT_THROW(RunRecorder{o}, InvalidInput);
  o = singleOptions();
  o.record_period = 0.0;
  EXPECT_THROW(RunRecorder{o}, InvalidInput);
}

// Two tractors side by side 10 m apart on y, same heading; rectangle footprints 2 m wide, 3 m
// ahead, 1 m behind: zone distance = 10 - 2 = 8 m, until RT2 closes in sideways.
RunRecorderOptions pairOptions() {
  RunRecorderOptions o = singleOptions();
  o.header.mode = "formation";
  o.tractors = 2;
  o.footprints[1] = o.footprints[0];
  o.antennas = {Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(1.0, 0.0)};
  o.zone_limit = 0.5;
  o.swaths = 4;
  o.segments = {3, 3};
  o.passes[1] = {RecorderPass{0, 2, {0.0, 5.0}, {10.0, 5.0}}, RecorderPass{2, 3, {10.0, 7.0}, {0.0, 7.0}}};
  return o;
}

TEST(RunRecorder, FormationWaitPerTurnEpisodeAndDistances) {
  RunRecorder r(pairOptions());
  RecorderSample s;
  for (int k = 0; k <= 12; ++k) {
    s.t = k;
    RecorderTractorSample& a = s.tractors[0];
    RecorderTractorSample& b = s.tractors[1];
    if (k < 4) {  // both on pass 0, 10 m apart sideways
      a = at(k, 0.0, 1.0, 0, 0, 0);
      b = at(k, 10.0 - k, 1.0, 0, 0, 0);  // closes to 7 m at k = 3
    } else if (k < 8) {  // RT1 turning; RT2 held at k = 5, 6 (inside episode 0)
      a = at(10.0, 0.0, 1.0, 2, 1, 0);
      b = at(4.0, 7.0, 1.0, 0, 0, 0);
      b.held = k == 5 || k == 6;
      if (b.held) b.speed = 0.0;
    } else if (k < 10) {  // RT1 on pass 1 already, RT2 turning: episode still open
      a = at(12.0 - k, 0.0, 1.0, 0, 2, 1);
      a.held = k == 9;
      b = at(10.0, 7.0, 1.0, 4, 1, 0);
    } else {  // both on pass 1: episode closed; a later hold is outside every episode
      a = at(12.0 - k, 0.0, 1.0, 0, 2, 1);
      a.held = k == 11;
      b = at(12.0 - k, 7.0, 1.0, 0, 2, 1);
    }
    r.add(s);
  }
  const RunMetrics m = r.metrics();
  ASSERT_EQ(m.tractors.size(), 2u);
  EXPECT_DOUBLE_EQ(m.tractors[1].wait_per_turn[0], 2.0);
  EXPECT_DOUBLE_EQ(m.tractors[0].wait_per_turn[0], 1.0);  // k = 9 counts, k = 11 does not
  EXPECT_DOUBLE_EQ(m.tractors[0].total_wait, 2.0);
  EXPECT_DOUBLE_EQ(m.tractors[0].mean_wait_per_turn, 1.0);  // one turn in the job
  // Closest first at k = 3 (side by side 7 m apart in y): rectangles 7 m minus the 2 m width.
  EXPECT_NEAR(m.min_rect_distance, 5.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.min_rect_distance_time, 3.0);
  EXPECT_NEAR(m.min_antenna_distance, 7.0, 1e-9);
  EXPECT_NEAR(m.min_base_distance, 7.0, 1e-9);
  EXPECT_FALSE(m.collision);
  EXPECT_FALSE(m.limit_violated_moving);
  EXPECT_DOUBLE_EQ(m.zone_limit, 0.5);
}

TEST(RunRecorder, OverlappingRectanglesAreACollision) {
  RunRecorder r(pairOptions());
  RecorderSample s;
  s.tractors[0] = at(0.0, 0.0, 1.0, 0, 0, 0);
  s.tractors[1] = at(0.0, 1.5, 1.0, 0, 0, 0);  // 2 m wide zones 1.5 m apart: overlap
  r.add(s);
  const RunMetrics m = r.metrics();
  EXPECT_TRUE(m.collision);
  EXPECT_TRUE(m.limit_violated_moving);
  EXPECT_DOUBLE_EQ(m.min_rect_distance_time, 0.0);
}

TEST(RunRecorder, FromTheShippedPaperScenario) {
  const ScenarioOptions sc = ScenarioOptions::fromFile(kRepo + "/config/scenarios/adjacent_rectangle.yaml");
  const Plan plan = planFormation(sc.field, sc.plan);
  const RunRecorderOptions o = RunRecorderOptions::fromScenario(sc, plan);
  EXPECT_EQ(o.tractors, 2);
  EXPECT_EQ(o.header.pass_order, "adjacent");
  EXPECT_EQ(o.header.safety_model, "rectangle");
  EXPECT_DOUBLE_EQ(o.zone_limit, 0.5);
  EXPECT_EQ(o.swaths, 12);
  // 12 swaths, two per formation pass: 6 passes per tractor, 5 turns.
  EXPECT_EQ(o.passes[0].size(), 6u);
  EXPECT_EQ(o.passes[1].size(), 6u);
  EXPECT_EQ(o.turns, 5);
  RunRecorder r(o);
  EXPECT_EQ(r.passesTotal(), 12);
}

}  // namespace
}  // namespace tractor_coop
