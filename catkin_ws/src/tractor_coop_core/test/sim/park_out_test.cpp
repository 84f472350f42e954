#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/sim/BatchSimulator.hpp"

namespace tractor_coop {
namespace {

const std::string kScenarios = std::string(TRACTOR_COOP_REPO_DIR) + "/config/scenarios";

// A pass of 3 points ending at (10, 5) heading 90 deg, then nothing: the route withParkOut extends.
TractorRoute routeEndingNorth() {
  TractorRoute r;
  r.tractor_id = "rt1";
  Segment first;
  first.points.resize(2);
  first.points[1].x = 1.0;
  Segment last;
  for (int i = 0; i < 3; ++i) {
    TrajectoryPoint p;
    p.x = 10.0;
    p.y = 3.0 + i;
    p.yaw = M_PI / 2;
    p.s = 7.0 + i;
    p.curvature = 0.1;
    p.speed = 0.8;
    p.turn_state = 5;
    p.direction = Direction::Forward;
    last.points.push_back(p);
  }
  r.segments = {first, last};
  return r;
}

TEST(ParkOut, DrivesOnStraightAlongTheLastHeadingInAtMostHalfMetreSteps) {
  const TractorRoute before = routeEndingNorth();
  const TractorRoute after = withParkOut(before, 1.2);  // ceil(1.2 / 0.5) = 3 points, 0.4 m apart
  ASSERT_EQ(after.segments.size(), 2u);
  EXPECT_EQ(after.segments[0].points.size(), before.segments[0].points.size());
  const std::vector<TrajectoryPoint>& pts = after.segments[1].points;
  ASSERT_EQ(pts.size(), 6u);
  for (int i = 1; i <= 3; ++i) {
    const TrajectoryPoint& p = pts[static_cast<std::size_t>(2 + i)];
    EXPECT_NEAR(p.x, 10.0, 1e-12) << i;
    EXPECT_NEAR(p.y, 5.0 + 0.4 * i, 1e-12) << i;
    EXPECT_NEAR(p.s, 9.0 + 0.4 * i, 1e-12) << i;
    EXPECT_EQ(p.curvature, 0.0) << i;
    EXPECT_EQ(p.yaw, M_PI / 2) << i;  // the rest is the last point's
    EXPECT_EQ(p.speed, 0.8) << i;
    EXPECT_EQ(p.turn_state, 5) << i;
    EXPECT_EQ(p.direction, Direction::Forward) << i;
  }
  EXPECT_EQ(pts[2].curvature, 0.1);  // the planned points are untouched
}

TEST(ParkOut, LeavesTheRouteAsItIsWithoutLengthOrWithoutALastLeg) {
  const TractorRoute r = routeEndingNorth();
  EXPECT_EQ(withParkOut(r, 0.0).segments[1].points.size(), 3u);
  EXPECT_EQ(withParkOut(r, -1.0).segments[1].points.size(), 3u);
  TractorRoute one_point = r;
  one_point.segments[1].points.resize(1);
  EXPECT_EQ(withParkOut(one_point, 2.0).segments[1].points.size(), 1u);
  EXPECT_TRUE(withParkOut(TractorRoute{}, 2.0).segments.empty());
}

TEST(ParkOut, LengthIsTheScenariosOrRt1RearPlusRt2FrontPlusLimitHysteresisAndHalfAMetre) {
  ScenarioOptions s = ScenarioOptions::fromFile(kScenarios + "/adjacent_rectangle.yaml");
  const Plan plan = planFormation(s.field, s.plan);
  ASSERT_LT(s.sim.park_out, 0.0);  // computed
  const double expected = s.rt1.footprint.l_rear + s.rt2.footprint.l_front + s.cooperation.zoneLimit() +
                          s.cooperation.zone_hysteresis + 0.5;
  EXPECT_EQ(parkOutLength(s, plan), expected);  // a rectangle: both routes end abreast
  EXPECT_NEAR(parkOutLength(s, plan), 2.7 + 3.3 + 0.5 + 0.1 + 0.5, 1e-12);  // the paper's tractors, rectangles
  s.sim.park_out = 4.0;
  EXPECT_EQ(parkOutLength(s, plan), 4.0);
  s.sim.park_out = 0.0;
  EXPECT_EQ(parkOutLength(s, plan), 0.0);
  s.mode = ScenarioOptions::Mode::Single;  // no RT2 to make room for
  s.sim.park_out = 4.0;
  EXPECT_EQ(parkOutLength(s, plan), 0.0);
}

// Slanted row ends: RT2's last pass may end further along the heading than RT1's; RT1 then parks
// that much further on, so that RT2 can finish its pass behind it.
TEST(ParkOut, ReachesPastTheEndOfRt2sRouteAlongRt1sLastHeading) {
  const ScenarioOptions s = ScenarioOptions::fromFile(kScenarios + "/adjacent_rectangle.yaml");
  const double clear = s.rt1.footprint.l_rear + s.rt2.footprint.l_front + s.cooperation.zoneLimit() +
                       s.cooperation.zone_hysteresis + 0.5;
  Plan plan;
  plan.routes.push_back(routeEndingNorth());  // RT1 ends at (10, 5) heading +y
  TractorRoute rt2 = routeEndingNorth();
  rt2.tractor_id = "rt2";
  for (auto& p : rt2.segments.back().points) p.x = 12.2;  // the adjacent swath, abreast
  plan.routes.push_back(rt2);
  EXPECT_NEAR(parkOutLength(s, plan), clear, 1e-12);
  for (auto& p : plan.routes[1].segments.back().points) p.y += 3.5;  // ends 3.5 m further on
  EXPECT_NEAR(parkOutLength(s, plan), clear + 3.5, 1e-12);
  for (auto& p : plan.routes[1].segments.back().points) p.y -= 6.0;  // ends 2.5 m short of RT1's end
  EXPECT_NEAR(parkOutLength(s, plan), clear, 1e-12);
}

}  // namespace
}  // namespace tractor_coop
