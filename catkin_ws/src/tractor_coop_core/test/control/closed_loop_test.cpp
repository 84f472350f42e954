#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "ClosedLoop.hpp"
#include "HandRoutes.hpp"
#include "ShippedTractor.hpp"

using namespace tractor_coop;
using namespace tractor_coop::test;

namespace {
void print(const std::string& what, const ClosedLoopResult& r) {
  auto row = [&](const char* kind, const ErrorStats& s) {
    std::printf("  %-28s %-13s n=%6ld mean=%+.4f mean|e|=%.4f rms=%.4f max=%.4f m\n", what.c_str(), kind, s.n,
                s.mean(), s.meanAbs(), s.rms(), s.max_abs);
  };
  row("straight", r.straight);
  row("turn forward", r.turn_forward);
  row("turn reverse", r.turn_reverse);
  std::printf("  %-28s time %.1f s, done %d\n", what.c_str(), r.time, r.done ? 1 : 0);
}
}  // namespace

// Full 100 m swath + the paper's reversing U-turn (w = 2.2 m, r = 4 m) + the next swath, closed loop
// with the shipped config (1.8 s dead time, 2.5 cm RTK noise, 0.2 deg heading noise).
class ClosedLoopShipped : public ::testing::TestWithParam<std::string> {};

TEST_P(ClosedLoopShipped, SwathTurnSwathMeetsThePaperAccuracy) {
  const TractorConfig t = shippedTractor(GetParam());
  const TractorRoute route = passTurnPass(100.0, 2.2, t.vehicle.min_turn_radius, t.vehicle.work_speed);
  const ClosedLoopResult r = runClosedLoop(route, t.vehicle, t.vehicle, t.gnss, t.tracker, 2016, 0.05, 900.0);
  print(GetParam() + " shipped", r);
  ASSERT_TRUE(r.done) << "route not finished after " << r.time << " s";
  EXPECT_LE(r.straight.rms(), 0.05);
  EXPECT_LE(r.straight.meanAbs(), 0.03);
  // Every T_F of the reversing turn in order (4 is the forward C->D variant, not used for w < 2r).
  const std::vector<TurnState> expected{0, 1, 2, 3, 5, 6, 7, 8, 9, 0};
  EXPECT_EQ(r.commanded_states, expected);
  EXPECT_EQ(r.vehicle_states, expected);
  // Turns: the plan's curvature steps (straight <-> 4 m arc) are anticipated by the preview.
  EXPECT_LE(r.turn_forward.rms(), 0.05);
  EXPECT_LE(r.turn_reverse.rms(), 0.05);
  // Ends at the end of the second pass, stopped.
  const TrajectoryPoint& end = route.segments.back().points.back();
  EXPECT_NEAR(r.final_pose.x, end.x, 0.15);
  EXPECT_NEAR(r.final_pose.y, end.y, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Tractors, ClosedLoopShipped, ::testing::Values("rt1", "rt2"));

TEST(ClosedLoop, SameSeedGivesTheSameRunAndAnotherSeedADifferentOne) {
  const TractorConfig t = shippedTractor("rt1");
  const TractorRoute route = passTurnPass(30.0, 2.2, 4.0, t.vehicle.work_speed);
  const ClosedLoopResult a = runClosedLoop(route, t.vehicle, t.vehicle, t.gnss, t.tracker, 9, 0.05, 600.0);
  const ClosedLoopResult b = runClosedLoop(route, t.vehicle, t.vehicle, t.gnss, t.tracker, 9, 0.05, 600.0);
  const ClosedLoopResult c = runClosedLoop(route, t.vehicle, t.vehicle, t.gnss, t.tracker, 10, 0.05, 600.0);
  EXPECT_EQ(a.final_pose.x, b.final_pose.x);
  EXPECT_EQ(a.final_pose.y, b.final_pose.y);
  EXPECT_EQ(a.final_pose.yaw, b.final_pose.yaw);
  EXPECT_EQ(a.straight.sum_sq, b.straight.sum_sq);
  EXPECT_NE(a.straight.sum_sq, c.straight.sum_sq);
}

TEST(ClosedLoop, DeadTimeCompensationIsWhatMakesTheAccuracy) {
  // The same run without the Smith predictor: a 1.8 s dead time at 3 km/h is 1.5 m of travel
  // before a steering command acts, which the plain law cannot cope with.
  TractorConfig t = shippedTractor("rt1");
  t.tracker.dead_time_compensation = false;
  const TractorRoute route = passTurnPass(100.0, 2.2, 4.0, t.vehicle.work_speed);
  const ClosedLoopResult r = runClosedLoop(route, t.vehicle, t.vehicle, t.gnss, t.tracker, 2016, 0.05, 900.0);
  print("rt1 no compensation", r);
  EXPECT_TRUE(!r.done || r.straight.rms() > 0.05);
}

TEST(ClosedLoop, ToleratesAModelMismatch) {
  // Plant slower and later than the follower believes: 2.0 s dead time, 1.0 s lag, 22 deg/s steering.
  const TractorConfig t = shippedTractor("rt1");
  VehicleParams plant = t.vehicle;
  plant.dead_time = 2.0;
  plant.speed_time_constant = 1.0;
  plant.max_steer_rate = 22.0 * M_PI / 180.0;
  const TractorRoute route = passTurnPass(100.0, 2.2, 4.0, t.vehicle.work_speed);
  const ClosedLoopResult r = runClosedLoop(route, plant, t.vehicle, t.gnss, t.tracker, 2016, 0.05, 900.0);
  print("rt1 model mismatch", r);
  ASSERT_TRUE(r.done);
  EXPECT_LE(r.straight.rms(), 0.05);
  EXPECT_LE(r.straight.meanAbs(), 0.03);
}

TEST(ClosedLoop, CorrelatedRtkNoiseStillMeetsThePaperAccuracy) {
  // Real RTK errors wander slowly; 2 s Gauss-Markov noise of the same 2.5 cm std.
  TractorConfig t = shippedTractor("rt1");
  t.gnss.rtk_noise_correlation_time = 2.0;
  const TractorRoute route = passTurnPass(100.0, 2.2, 4.0, t.vehicle.work_speed);
  const ClosedLoopResult r = runClosedLoop(route, t.vehicle, t.vehicle, t.gnss, t.tracker, 2016, 0.05, 900.0);
  print("rt1 correlated rtk 2 s", r);
  ASSERT_TRUE(r.done);
  EXPECT_LE(r.straight.rms(), 0.05);
  EXPECT_LE(r.straight.meanAbs(), 0.03);
}
