#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/planning/TurnPlanner.hpp"

using namespace tractor_coop;

namespace {

// Curvature from the points alone: the circle through three neighbours (Menger curvature),
// skipping triples across a change of driving direction (a cusp, not a curve).
double maxNumericCurvature(const std::vector<TrajectoryPoint>& pts) {
  double k = 0.0;
  for (std::size_t i = 2; i < pts.size(); ++i) {
    const auto& a = pts[i - 2];
    const auto& b = pts[i - 1];
    const auto& c = pts[i];
    if (a.direction != b.direction || b.direction != c.direction) continue;
    const double ab = std::hypot(b.x - a.x, b.y - a.y), bc = std::hypot(c.x - b.x, c.y - b.y),
                 ca = std::hypot(a.x - c.x, a.y - c.y);
    const double area2 = std::abs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
    if (ab * bc * ca < 1e-12) continue;
    k = std::max(k, 2.0 * area2 / (ab * bc * ca));
  }
  return k;
}

// Checks positions agree with yaw, direction and spacing: each step moves along +-heading.
void expectConsistentMotion(const TurnTrajectory& t, double spacing) {
  for (std::size_t i = 1; i < t.points.size(); ++i) {
    const auto& a = t.points[i - 1];
    const auto& b = t.points[i];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double ds = std::hypot(dx, dy);
    EXPECT_LE(ds, spacing + 1e-9);
    EXPECT_NEAR(b.s - a.s, ds, 1e-3 * spacing) << "s is the arc length";
    const double mid = a.yaw + 0.5 * wrapAngle(b.yaw - a.yaw);
    const double along = (dx * std::cos(mid) + dy * std::sin(mid)) * static_cast<double>(b.direction);
    EXPECT_NEAR(along, ds, 1e-6) << "point " << i << " moves along its heading in its direction";
  }
}

const Pose2 kExit{106.0, 3.3, 0.0};  // end of an eastward pass

Pose2 entryAt(double w) { return {106.0, 3.3 + w, M_PI}; }

std::vector<int> statesInOrder(const TurnTrajectory& t) {
  std::vector<int> s;
  for (const auto& p : t.points) {
    if (s.empty() || s.back() != p.turn_state) s.push_back(p.turn_state);
  }
  return s;
}

}  // namespace

TEST(TurnPlanner, PaperAdjacentUTurnReversesAndHasNineStates) {
  TurnOptions o;  // paper: r = 4 m; formation passes 4.4 m apart
  const TurnTrajectory t = planUTurn9(kExit, entryAt(4.4), o);
  EXPECT_EQ(statesInOrder(t), (std::vector<int>{1, 2, 3, 5, 6, 7, 8, 9}));
  std::set<int> reversing;
  for (const auto& p : t.points) {
    if (p.direction == Direction::Reverse) reversing.insert(p.turn_state);
    EXPECT_DOUBLE_EQ(p.speed, o.turn_speed);
  }
  EXPECT_EQ(reversing, (std::set<int>{3, 7}));
  // 2 + pi r / 2 + (2r - w) + pi r / 2 + 2 + 2 + 2
  EXPECT_NEAR(t.length(), 2.0 + 2.0 * M_PI + 3.6 + 2.0 * M_PI + 6.0, 1e-9);
  EXPECT_NEAR(t.reverse_length, 3.6 + 2.0, 1e-9);
  EXPECT_NEAR(t.depth, 2.0 + 4.0, 1e-9);
  // Default turn speed chosen so this turn lasts about the paper's 52.3 s.
  EXPECT_NEAR(t.duration(o.turn_speed), 52.3, 0.5);
  const auto& g = t.points.back();
  EXPECT_NEAR(g.x, 106.0, 1e-9);
  EXPECT_NEAR(g.y, 7.7, 1e-9);
  EXPECT_NEAR(std::abs(wrapAngle(g.yaw - M_PI)), 0.0, 1e-9);
  expectConsistentMotion(t, o.point_spacing);
}

TEST(TurnPlanner, UTurnGoesForwardFromCToDWhenSpacingAllows) {
  const TurnTrajectory t = planUTurn9(kExit, entryAt(8.8), TurnOptions{});
  EXPECT_EQ(statesInOrder(t), (std::vector<int>{1, 2, 4, 5, 6, 7, 8, 9}));
}

TEST(TurnPlanner, ForwardTurnNeverReverses) {
  TurnOptions o;
  const TurnTrajectory t = planForwardTurn(kExit, entryAt(8.8), o);
  for (const auto& p : t.points) EXPECT_EQ(p.direction, Direction::Forward);
  EXPECT_EQ(statesInOrder(t), (std::vector<int>{1, 2, 4, 5, 8, 9}));
  EXPECT_NEAR(t.length(), 2.0 + 4.0 * M_PI + 0.8 + 2.0, 1e-6);
  EXPECT_NEAR(t.depth, 6.0, 1e-6);
  EXPECT_DOUBLE_EQ(t.reverse_length, 0.0);
  expectConsistentMotion(t, o.point_spacing);
}

TEST(TurnPlanner, ForwardBulbTurnForNarrowSpacingNeedsDeeperHeadland) {
  const TurnTrajectory t = planForwardTurn(kExit, entryAt(4.4), TurnOptions{});
  for (const auto& p : t.points) EXPECT_EQ(p.direction, Direction::Forward);
  EXPECT_GT(t.depth, 6.0 + 1.0);
  EXPECT_LE(maxNumericCurvature(t.points), 1.0 / 4.0 + 1e-6);
  EXPECT_NEAR(t.points.back().y, 7.7, 1e-6);
}

TEST(TurnPlanner, RightTurnsMirrorLeftTurns) {
  const TurnTrajectory left = planForwardTurn(kExit, entryAt(13.2), TurnOptions{});
  const TurnTrajectory right = planForwardTurn(kExit, entryAt(-13.2), TurnOptions{});
  ASSERT_EQ(left.points.size(), right.points.size());
  for (std::size_t i = 0; i < left.points.size(); ++i) {
    EXPECT_NEAR(right.points[i].x, left.points[i].x, 1e-6);
    EXPECT_NEAR(right.points[i].y - 3.3, -(left.points[i].y - 3.3), 1e-6);
    EXPECT_NEAR(right.points[i].curvature, -left.points[i].curvature, 1e-12);
  }
}

TEST(TurnPlanner, PropertyRadiusRespectedAndLandsOnNextPass) {
  TurnOptions o;
  for (double yaw : {0.0, 0.7, M_PI, -2.0}) {
    for (double w = -30.0; w <= 30.0; w += 0.55) {
      if (std::abs(w) < 0.3) continue;
      const Pose2 exit{10.0, -5.0, yaw};
      // Entry offset so the next row starts 1.5 m further out than this one ends.
      const Eigen::Vector2d e = exit.toMap({1.5, w});
      const Pose2 entry{e.x(), e.y(), yaw + M_PI};
      for (TurnType type : {TurnType::UTurn9, TurnType::Forward}) {
        SCOPED_TRACE(turnTypeName(type) + " w = " + std::to_string(w) + " yaw = " + std::to_string(yaw));
        const TurnTrajectory t = planTurn(type, exit, entry, o);
        double kmax = 0.0;
        for (const auto& p : t.points) kmax = std::max(kmax, std::abs(p.curvature));
        EXPECT_LE(kmax, 1.0 / o.min_turn_radius + 1e-12);
        EXPECT_LE(maxNumericCurvature(t.points), 1.0 / o.min_turn_radius * (1.0 + 1e-6));
        EXPECT_NEAR(t.points.front().x, exit.x, 1e-9);
        EXPECT_NEAR(t.points.back().x, entry.x, 1e-6);
        EXPECT_NEAR(t.points.back().y, entry.y, 1e-6);
        EXPECT_EQ(t.points.back().turn_state, 9);
        EXPECT_GE(t.depth, 1.5 + o.lead_in - 1e-9);
        if (type == TurnType::Forward) {
          EXPECT_DOUBLE_EQ(t.reverse_length, 0.0);
        }
        expectConsistentMotion(t, o.point_spacing);
      }
    }
  }
}

TEST(TurnPlanner, AutoChoosesForwardFromTwoRadii) {
  TurnOptions o;
  EXPECT_EQ(autoTurnType(4.4, o), TurnType::UTurn9);
  EXPECT_EQ(autoTurnType(-7.99, o), TurnType::UTurn9);
  EXPECT_EQ(autoTurnType(8.0, o), TurnType::Forward);
  EXPECT_EQ(autoTurnType(-8.8, o), TurnType::Forward);
}

TEST(TurnPlanner, RejectsBadGeometryAndOptions) {
  TurnOptions o;
  EXPECT_THROW(planUTurn9(kExit, Pose2{106.0, 7.7, 0.0}, o), InvalidInput);  // same heading
  EXPECT_THROW(planForwardTurn(kExit, Pose2{106.0, 3.3, M_PI}, o), InvalidInput);  // same line
  o.settle = 3.0;
  try {
    planUTurn9(kExit, entryAt(4.4), o);
    FAIL() << "settle > lead_in accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()),
              "planner.settle = 3: must be <= planner.lead_in = 2 (F would lie inside the worked row)");
  }
  o = TurnOptions{};
  o.min_turn_radius = 0.0;
  EXPECT_THROW(planForwardTurn(kExit, entryAt(8.8), o), InvalidInput);
}
