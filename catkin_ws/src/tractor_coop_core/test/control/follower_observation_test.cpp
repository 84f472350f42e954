// observeFollower: the one way the batch simulator and the ROS navigator tell the cooperation
// about a route-following tractor (vehicle view of T_F and pass, prediction fields).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ClosedLoop.hpp"
#include "HandRoutes.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/control/FollowerObservation.hpp"

using namespace tractor_coop;
using namespace tractor_coop::test;

namespace {
struct Rt1 {
  VehicleParams vehicle;
  GnssParams gnss;
  TrackerParams tracker;
};
Rt1 loadRt1() {
  const YamlReader doc = YamlReader::fromFile(std::string(TRACTOR_COOP_REPO_DIR) + "/config/tractors/rt1.yaml");
  return {VehicleParams::fromYaml(doc), GnssParams::fromYaml(doc), TrackerParams::fromYaml(doc)};
}
TractorObservation observe(const ClosedLoopSim& sim, const TractorRoute& route, const std::vector<RoutePassRef>& passes,
                           const CooperationCommand& command, double max_speed) {
  FollowerObservationInput in;
  in.estimate = sim.plant.pose();
  in.speed = sim.plant.speed();
  in.curvature = sim.plant.curvature();
  in.command = &command;
  in.max_speed = max_speed;
  return observeFollower(sim.follower, route, passes, in);
}
}  // namespace

TEST(FollowerObservation, PassTableGivesEachTurnThePassItLeaves) {
  const Rt1 t = loadRt1();
  const TractorRoute route = passTurnPass(40.0, 2.2, 4.0, t.vehicle.work_speed);
  const std::vector<RoutePassRef> table = routePassTable(route);
  ASSERT_EQ(table.size(), route.segments.size());
  ASSERT_EQ(table.size(), 3u);
  EXPECT_EQ(table[0].ordinal, 0);
  EXPECT_EQ(table[1].ordinal, 0);  // the turn: still the pass it leaves
  EXPECT_EQ(table[2].ordinal, 1);
  EXPECT_DOUBLE_EQ(table[1].end.x(), route.segments[0].points.back().x);
  EXPECT_DOUBLE_EQ(table[2].start.y(), route.segments[2].points.front().y);
}

TEST(FollowerObservation, ReportsTheVehicleViewAndThePredictionFields) {
  const Rt1 t = loadRt1();
  const TractorRoute route = passTurnPass(40.0, 2.2, 4.0, t.vehicle.work_speed);
  const std::vector<RoutePassRef> passes = routePassTable(route);
  ClosedLoopSim sim(route, t.vehicle, t.gnss, t.tracker, 5, 0.05);
  CooperationCommand cmd;
  const double vmax = t.vehicle.robot_max_speed;

  // Working on the pass: forward plan speed, stop distance about the way to the first cusp.
  ASSERT_TRUE(sim.runUntil([&] { return sim.plant.pose().x > 10.0; }, 60.0));
  TractorObservation o = observe(sim, route, passes, cmd, vmax);
  EXPECT_EQ(o.turn_state, kWorking);
  EXPECT_EQ(o.pass_index, 0);
  EXPECT_NEAR(o.intended_speed, std::min(t.vehicle.work_speed, vmax), 1e-9);
  EXPECT_GT(o.stop_distance, 30.0 - 1.0);  // ~30 m of pass left, then the turn's forward leg
  EXPECT_TRUE(std::isinf(o.rollout_distance));
  EXPECT_EQ(o.pose.x, sim.plant.pose().x);
  // Formation setpoint replaces the plan speed on a pass; the limit caps it.
  cmd.speed_setpoint = 0.5;
  EXPECT_NEAR(observe(sim, route, passes, cmd, vmax).intended_speed, std::min(0.5, vmax), 1e-9);
  cmd.speed_limit = 0.2;
  EXPECT_NEAR(observe(sim, route, passes, cmd, vmax).intended_speed, 0.2, 1e-9);
  cmd = CooperationCommand{};

  // The navigator enters the turn 1.8 s (dead time) before the vehicle: the observation keeps
  // the vehicle's T_F 0 until the vehicle itself turns.
  ASSERT_TRUE(sim.runUntil([&] { return sim.follower.turnState() != kWorking; }, 120.0));
  ASSERT_EQ(sim.follower.vehicleTurnState(), kWorking);
  o = observe(sim, route, passes, cmd, vmax);
  EXPECT_EQ(o.turn_state, kWorking);
  EXPECT_EQ(o.pass_index, 0);

  // Past the first cusp the navigator drives reverse while the vehicle still rolls forward:
  // negative intended speed and a finite roll-out to the cusp.
  ASSERT_TRUE(sim.runUntil(
      [&] { return sim.follower.direction() == Direction::Reverse && sim.follower.vehicleDirection() == Direction::Forward; },
      120.0));
  o = observe(sim, route, passes, cmd, vmax);
  EXPECT_LT(o.intended_speed, 0.0);
  EXPECT_TRUE(std::isfinite(o.rollout_distance));
  EXPECT_GE(o.rollout_distance, 0.0);
  EXPECT_LT(o.rollout_distance, 3.0);

  // Finished: nothing more to drive.
  ASSERT_TRUE(sim.runUntil([&] { return sim.follower.done(); }, 400.0));
  o = observe(sim, route, passes, cmd, vmax);
  EXPECT_TRUE(o.route_done);
  EXPECT_EQ(o.pass_index, 1);
  EXPECT_EQ(o.intended_speed, 0.0);
  EXPECT_EQ(o.stop_distance, 0.0);
}

TEST(FollowerObservation, RestDistanceIsHowFarTheTractorStillRollsWhenHeld) {
  // Held at full speed on the pass, and again 1.0 s into the hold (commands in flight are stops):
  // the rest distance said at that moment is the way the plant then covers to standstill.
  for (const double held_before : {0.0, 1.0}) {
    SCOPED_TRACE(held_before);
    const Rt1 t = loadRt1();
    const TractorRoute route = passTurnPass(40.0, 2.2, 4.0, t.vehicle.work_speed);
    const std::vector<RoutePassRef> passes = routePassTable(route);
    ClosedLoopSim sim(route, t.vehicle, t.gnss, t.tracker, 5, 0.05);
    ASSERT_TRUE(sim.runUntil([&] { return sim.plant.pose().x > 15.0; }, 60.0));
    sim.follower.stop();
    for (const double until = sim.time + held_before; sim.time < until - 1e-9;) sim.step();
    const double rest = observe(sim, route, passes, CooperationCommand{}, t.vehicle.robot_max_speed).rest_distance;
    const Eigen::Vector2d from = sim.plant.pose().position();
    ASSERT_TRUE(sim.runUntil([&] { return sim.plant.speed() == 0.0; }, 20.0));
    const double rolled = (sim.plant.pose().position() - from).norm();
    EXPECT_GT(rolled, 0.5);  // 1.8 s dead time at 0.83 m/s and braking: a real distance
    EXPECT_NEAR(rest, rolled, 0.05);
  }
}

TEST(FollowerObservation, RejectsAnEmptyPassTableAndANonPositiveSpeedLimit) {
  const Rt1 t = loadRt1();
  const TractorRoute route = passTurnPass(40.0, 2.2, 4.0, t.vehicle.work_speed);
  const RouteFollower follower(route, t.vehicle, t.tracker);
  FollowerObservationInput in;
  in.max_speed = 1.0;
  EXPECT_THROW(observeFollower(follower, route, {}, in), InvalidInput);
  in.max_speed = 0.0;
  EXPECT_THROW(observeFollower(follower, route, routePassTable(route), in), InvalidInput);
}
