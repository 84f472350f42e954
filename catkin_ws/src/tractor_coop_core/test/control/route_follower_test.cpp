#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <functional>
#include <new>
#include <string>

#include "ClosedLoop.hpp"
#include "HandRoutes.hpp"
#include "ShippedTractor.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/testing/ErrorOf.hpp"

// Counts heap allocations while `g_counting` is set (this test executable only). The replacement
// pair is malloc/free by design; GCC cannot see that new and delete here are both replaced.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace
void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace tractor_coop;
using tractor_coop::test_support::errorOf;
using namespace tractor_coop::test;

TEST(RouteFollower, StopHoldsTheTractorAndResumeCarriesOn) {
  const TractorConfig t = shippedTractor("rt1");
  const TractorRoute route = passTurnPass(40.0, 2.2, 4.0, t.vehicle.work_speed);
  ClosedLoopSim sim(route, t.vehicle, t.gnss, t.tracker, 3, 0.05);
  ASSERT_TRUE(sim.runUntil([&] { return sim.plant.pose().x > 15.0; }, 60.0));
  sim.follower.stop();
  EXPECT_TRUE(sim.follower.stopped());
  sim.step();
  EXPECT_EQ(sim.cmd.speed, 0.0);
  // Dead time 1.8 s, then braking at most max_decel from 0.83 m/s: stopped within ~5 s.
  for (int i = 0; i < 120; ++i) sim.step();
  EXPECT_EQ(sim.plant.speed(), 0.0);
  const double x_stop = sim.plant.pose().x;
  for (int i = 0; i < 200; ++i) sim.step();
  EXPECT_EQ(sim.plant.pose().x, x_stop);
  EXPECT_EQ(sim.follower.turnState(), kWorking);
  sim.follower.resume();
  ASSERT_TRUE(sim.runUntil([&] { return sim.follower.done(); }, 400.0));
  EXPECT_NEAR(sim.plant.pose().x, 0.0, 0.15);  // end of the second pass
}

TEST(RouteFollower, SpeedLimitCapsAndSetpointReplacesThePlanOnPasses) {
  const TractorConfig t = shippedTractor("rt1");
  const TractorRoute route = passTurnPass(60.0, 2.2, 4.0, t.vehicle.work_speed);
  ClosedLoopSim sim(route, t.vehicle, t.gnss, t.tracker, 4, 0.05);
  sim.follower.setSpeedLimit(0.5);
  ASSERT_TRUE(sim.runUntil([&] { return sim.time > 20.0; }, 30.0));
  EXPECT_NEAR(sim.cmd.speed, 0.5, 1e-12);
  EXPECT_NEAR(sim.plant.speed(), 0.5, 1e-3);
  // Formation control asks for more than the plan's 3.0 km/h: allowed up to the robot limit 3.5 km/h.
  sim.follower.setSpeedLimit(std::numeric_limits<double>::infinity());
  sim.follower.setSpeedSetpoint(0.95);
  sim.step();
  EXPECT_NEAR(sim.cmd.speed, 0.95, 1e-12);
  sim.follower.setSpeedSetpoint(2.0);
  sim.step();
  EXPECT_NEAR(sim.cmd.speed, t.vehicle.robot_max_speed, 1e-12);
  // In the turn the plan's speed applies again.
  ASSERT_TRUE(sim.runUntil([&] { return sim.follower.turnState() == 2; }, 120.0));
  EXPECT_NEAR(std::abs(sim.cmd.speed), t.vehicle.work_speed, 1e-12);
  EXPECT_THROW(sim.follower.setSpeedLimit(-1.0), InvalidInput);
}

TEST(RouteFollower, SkipTurnStepAbandonsTheReverseLegAndFinishesTheTurn) {
  const TractorConfig t = shippedTractor("rt1");
  const TractorRoute route = passTurnPass(30.0, 2.2, 4.0, t.vehicle.work_speed);
  ClosedLoopSim sim(route, t.vehicle, t.gnss, t.tracker, 5, 0.05);
  EXPECT_FALSE(sim.follower.skipTurnStep());  // working on a pass: nothing to skip
  ASSERT_TRUE(sim.runUntil([&] { return sim.follower.turnState() == 7; }, 200.0));
  // Reverse for a couple of seconds, then give up the leg (deadlock avoidance in the paper).
  for (int i = 0; i < 60; ++i) sim.step();
  ASSERT_EQ(sim.follower.turnState(), 7);
  EXPECT_EQ(sim.follower.direction(), Direction::Reverse);
  EXPECT_TRUE(sim.follower.skipTurnStep());
  EXPECT_EQ(sim.follower.turnState(), 8);
  EXPECT_EQ(sim.follower.direction(), Direction::Forward);
  std::vector<TurnState> seen;
  ASSERT_TRUE(sim.runUntil(
      [&] {
        if (seen.empty() || seen.back() != sim.follower.turnState()) seen.push_back(sim.follower.turnState());
        return sim.follower.done();
      },
      300.0));
  EXPECT_EQ(seen, (std::vector<TurnState>{8, 9, 0}));
  EXPECT_NEAR(sim.plant.pose().x, 0.0, 0.15);
  EXPECT_NEAR(sim.plant.pose().y, 2.2, 0.1);
  EXPECT_FALSE(sim.follower.skipTurnStep());  // finished
}

TEST(RouteFollower, ForwardOnlyTurnEntersItsStatesInOrder) {
  const TractorConfig t = shippedTractor("rt1");
  const TractorRoute route = passTurnPass(30.0, 8.8, 4.0, t.vehicle.work_speed, true);
  const ClosedLoopResult r = runClosedLoop(route, t.vehicle, t.vehicle, t.gnss, t.tracker, 6, 0.05, 400.0);
  ASSERT_TRUE(r.done);
  EXPECT_EQ(r.commanded_states, (std::vector<TurnState>{0, 1, 2, 4, 5, 8, 9, 0}));
  EXPECT_EQ(r.turn_reverse.n, 0);
  EXPECT_LE(r.straight.rms(), 0.05);
  EXPECT_LE(r.turn_forward.rms(), 0.05);
}

TEST(RouteFollower, ExposesThePassGeometryAndDistanceToItsEnd) {
  const TractorConfig t = shippedTractor("rt1");
  const TractorRoute route = passTurnPass(50.0, 2.2, 4.0, t.vehicle.work_speed);
  ClosedLoopSim sim(route, t.vehicle, t.gnss, t.tracker, 7, 0.05);
  ASSERT_TRUE(sim.runUntil([&] { return sim.plant.pose().x > 20.0; }, 60.0));
  RouteFollower& f = sim.follower;
  EXPECT_EQ(f.passSegmentIndex(), 0u);
  EXPECT_EQ(f.passSwath(), 0);
  EXPECT_NEAR(f.passStart().x(), 0.0, 1e-12);
  EXPECT_NEAR(f.passEnd().x(), 50.0, 1e-9);
  EXPECT_NEAR(f.distanceToPassEnd(), 50.0 - sim.plant.pose().x, 0.1);  // from the noisy estimate
  EXPECT_NEAR(f.lateralError(), 0.0, 0.1);
  // The commanded view runs a dead time ahead of the vehicle: ~1.5 m at 3 km/h.
  EXPECT_NEAR(f.predictedPose().x - sim.plant.pose().x, t.vehicle.dead_time * t.vehicle.work_speed, 0.2);
  // During the turn the cooperation layer measures against the pass the turn leads to.
  ASSERT_TRUE(sim.runUntil([&] { return f.vehicleTurnState() == 3; }, 120.0));
  EXPECT_EQ(f.vehicleSegmentIndex(), 1u);
  EXPECT_EQ(f.passSegmentIndex(), 2u);
  EXPECT_EQ(f.passSwath(), 1);
  EXPECT_NEAR(f.passStart().y(), 2.2, 1e-9);
}

TEST(RouteFollower, PerStepPathDoesNotAllocate) {
  const TractorConfig t = shippedTractor("rt1");
  const TractorRoute route = passTurnPass(30.0, 2.2, 4.0, t.vehicle.work_speed);
  ClosedLoopSim sim(route, t.vehicle, t.gnss, t.tracker, 8, 0.05);
  sim.step();  // first update initialises the models
  g_allocations = 0;
  g_counting = true;
  // Over the whole route: pass, every turn leg and cusp, the next pass, the final stop.
  long steps = 0;
  while (!sim.follower.done() && steps < 20000) {
    sim.step();
    ++steps;
  }
  g_counting = false;
  EXPECT_TRUE(sim.follower.done());
  EXPECT_EQ(g_allocations.load(), 0) << "over " << steps << " steps";
}

TEST(RouteFollower, RejectsMalformedRoutes) {
  const VehicleParams v;
  const TrackerParams tp;
  TractorRoute empty;
  empty.tractor_id = "rt1";
  EXPECT_EQ(errorOf([&] { RouteFollower(empty, v, tp); }), "route rt1.segments = <empty>: needs a segment");
  TractorRoute r = passTurnPass(10.0, 2.2, 4.0, 0.8);
  r.segments[1].points[5].s = 0.1;
  EXPECT_EQ(errorOf([&] { RouteFollower(r, v, tp); }),
            "route rt1.segments[1].points[5].s = 0.1: must not be below the previous point's s = 0.4");
  r = passTurnPass(10.0, 2.2, 4.0, 0.8);
  r.segments[1].points[3].turn_state = 12;
  EXPECT_EQ(errorOf([&] { RouteFollower(r, v, tp); }),
            "route rt1.segments[1].points[3].turn_state = 12: must be 0 (working) or 1..9");
  r = passTurnPass(10.0, 2.2, 4.0, 0.8);
  r.segments[0].points[2].speed = -1.0;
  EXPECT_EQ(errorOf([&] { RouteFollower(r, v, tp); }), "route rt1.segments[0].points[2].speed = -1: must be >= 0");
}
