#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "ClosedLoop.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/planning/CoveragePlanner.hpp"

using namespace tractor_coop;
using namespace tractor_coop::test;

namespace {
std::string repo(const std::string& rel) { return std::string(TRACTOR_COOP_REPO_DIR) + "/" + rel; }

struct RouteRun {
  ErrorStats straight, turn_forward, turn_reverse;
  std::vector<TurnState> states;
  bool done = false;
  double time = 0.0;
};

// Follows one planned route from the plan's start pose, closed loop with the tractor's shipped config.
RouteRun follow(const Plan& plan, std::size_t which, const std::string& tractor_id) {
  const YamlReader doc = YamlReader::fromFile(repo("config/tractors/" + tractor_id + ".yaml"));
  const VehicleParams v = VehicleParams::fromYaml(doc);
  const GnssParams g = GnssParams::fromYaml(doc);
  const TrackerParams t = TrackerParams::fromYaml(doc);
  const TractorRoute& route = plan.routes[which];
  VehiclePlant plant(v, plan.start_poses[which]);
  GnssImuSensor sensor(g, 17 + which);
  RouteFollower follower(route, v, t);
  RouteRun r;
  const double dt = 0.05;
  for (double time = 0.0; time < 3600.0 && !follower.done(); time += dt) {
    const FollowerCommand c = follower.update(sensor.measure(plant.pose(), dt).pose, dt);
    plant.command(c.curvature, c.speed);
    plant.step(dt);
    if (r.states.empty() || r.states.back() != follower.turnState()) r.states.push_back(follower.turnState());
    if (std::abs(plant.speed()) > 0.05) {
      const double e = trueLateralError(route.segments[follower.vehicleSegmentIndex()], follower.vehicleLegFirst(),
                                        follower.vehicleLegLast(), plant.pose());
      if (follower.vehicleTurnState() == kWorking) r.straight.add(e);
      else if (follower.vehicleDirection() == Direction::Forward) r.turn_forward.add(e);
      else r.turn_reverse.add(e);
    }
    r.time = time + dt;
  }
  r.done = follower.done();
  return r;
}

void print(const std::string& what, const RouteRun& r) {
  auto row = [&](const char* kind, const ErrorStats& s) {
    std::printf("  %-22s %-13s n=%6ld mean=%+.4f mean|e|=%.4f rms=%.4f max=%.4f m\n", what.c_str(), kind, s.n,
                s.mean(), s.meanAbs(), s.rms(), s.max_abs);
  };
  row("straight", r.straight);
  row("turn forward", r.turn_forward);
  row("turn reverse", r.turn_reverse);
  std::printf("  %-22s time %.1f s, done %d\n", what.c_str(), r.time, r.done ? 1 : 0);
}

Plan paperPlan(const std::string& order) {
  const YamlReader cfg = YamlReader::fromFile(repo("config/fields/paper.yaml"));
  PlanOptions o = PlanOptions::fromYaml(cfg.child("planner"));
  if (order == "skip") o.order = PlanOptions::Order::Skip;
  return planFormation(Field::fromYaml(cfg.child("field")), o);
}

// The T_F sequence a route's turns should produce, read from the plan itself.
std::vector<TurnState> plannedStates(const TractorRoute& route) {
  std::vector<TurnState> s;
  for (const Segment& seg : route.segments)
    for (const TrajectoryPoint& p : seg.points)
      if (s.empty() || s.back() != p.turn_state) s.push_back(p.turn_state);
  return s;
}
}  // namespace

// The planner's formation routes on the paper's field (12 swaths of 2.2 m, 100 m rows), each
// tractor followed alone (no cooperation), adjacent order (reversing 9-state turns, 4.4 m) and
// skip-1 order (forward Dubins turns, 8.8 m).
class PlannedRoutes : public ::testing::TestWithParam<std::string> {};

TEST_P(PlannedRoutes, BothTractorsFollowTheWholePlanWithinThePaperAccuracy) {
  const Plan plan = paperPlan(GetParam());
  ASSERT_EQ(plan.routes.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string id = plan.routes[i].tractor_id;
    const RouteRun r = follow(plan, i, id);
    print(id + " " + GetParam(), r);
    ASSERT_TRUE(r.done) << id << " not finished after " << r.time << " s";
    EXPECT_LE(r.straight.rms(), 0.05) << id;
    EXPECT_LE(r.straight.meanAbs(), 0.03) << id;
    EXPECT_LE(r.turn_forward.rms(), 0.10) << id;
    EXPECT_LE(r.turn_reverse.rms(), 0.10) << id;
    EXPECT_EQ(r.states, plannedStates(plan.routes[i])) << id;
    if (GetParam() == "adjacent") EXPECT_GT(r.turn_reverse.n, 0) << id;
    else EXPECT_EQ(r.turn_reverse.n, 0) << id;
  }
}

INSTANTIATE_TEST_SUITE_P(PaperField, PlannedRoutes, ::testing::Values("adjacent", "skip"));
